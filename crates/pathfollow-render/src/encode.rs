//! Pictures to files: PNG, and animated GIF (each frame quantized to its own 256-colour
//! palette by the `gif` crate's NeuQuant at sampling speed 25 of 30: nearly three times
//! faster than its default 10, with no difference that shows on these flat-shaded scenes).

use crate::gpu::Picture;

/// A picture as PNG bytes.
pub fn png(picture: &Picture) -> Result<Vec<u8>, String> {
    let mut out = Vec::new();
    let encoder = image::codecs::png::PngEncoder::new(&mut out);
    image::ImageEncoder::write_image(
        encoder,
        &picture.rgba,
        picture.width,
        picture.height,
        image::ExtendedColorType::Rgba8,
    )
    .map_err(|e| e.to_string())?;
    Ok(out)
}

/// Builds an animated GIF frame by frame.
pub struct GifWriter {
    encoder: gif::Encoder<Vec<u8>>,
    delay_cs: u16,
}

impl GifWriter {
    /// A looping GIF of `width x height` at `fps` frames a second (GIF delays are in
    /// hundredths of a second, so the rate is rounded to that).
    pub fn new(width: u16, height: u16, fps: f64) -> Result<GifWriter, String> {
        let mut encoder =
            gif::Encoder::new(Vec::new(), width, height, &[]).map_err(|e| e.to_string())?;
        encoder
            .set_repeat(gif::Repeat::Infinite)
            .map_err(|e| e.to_string())?;
        let delay_cs = (100.0 / fps).round().clamp(2.0, 65535.0) as u16;
        Ok(GifWriter { encoder, delay_cs })
    }

    /// Adds one frame.
    pub fn add(&mut self, picture: &Picture) -> Result<(), String> {
        let mut rgba = picture.rgba.clone();
        let mut frame =
            gif::Frame::from_rgba_speed(picture.width as u16, picture.height as u16, &mut rgba, 25);
        frame.delay = self.delay_cs;
        self.encoder.write_frame(&frame).map_err(|e| e.to_string())
    }

    /// The finished file.
    pub fn finish(self) -> Result<Vec<u8>, String> {
        self.encoder.into_inner().map_err(|e| e.to_string())
    }
}
