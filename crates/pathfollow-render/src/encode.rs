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

/// Builds an H.264 MP4 frame by frame: OpenH264 (built from source by the `openh264`
/// crate, nothing to install) encodes, the `mp4` crate muxes. Width and height must be even.
pub struct Mp4Writer {
    encoder: openh264::encoder::Encoder,
    writer: Option<mp4::Mp4Writer<std::io::Cursor<Vec<u8>>>>,
    width: u32,
    height: u32,
    frame_ticks: u32,
    frames: u64,
}

/// The 90 kHz clock of MP4 video tracks.
const TIMESCALE: u32 = 90_000;

impl Mp4Writer {
    /// An MP4 of `width x height` (both even) at `fps` pictures a second.
    pub fn new(width: u32, height: u32, fps: f64) -> Result<Mp4Writer, String> {
        if !width.is_multiple_of(2) || !height.is_multiple_of(2) {
            return Err(format!(
                "an MP4 needs an even width and height, not {width}x{height}"
            ));
        }
        let config = openh264::encoder::EncoderConfig::new()
            .max_frame_rate(openh264::encoder::FrameRate::from_hz(fps as f32))
            .bitrate(openh264::encoder::BitRate::from_bps(
                (width * height * 4).max(500_000),
            ));
        let encoder = openh264::encoder::Encoder::with_api_config(
            openh264::OpenH264API::from_source(),
            config,
        )
        .map_err(|e| e.to_string())?;
        Ok(Mp4Writer {
            encoder,
            writer: None,
            width,
            height,
            frame_ticks: (f64::from(TIMESCALE) / fps).round().max(1.0) as u32,
            frames: 0,
        })
    }

    /// Adds one picture of the writer's size.
    pub fn add(&mut self, picture: &Picture) -> Result<(), String> {
        if (picture.width, picture.height) != (self.width, self.height) {
            return Err("every picture of an MP4 must have the same size".into());
        }
        let rgba = openh264::formats::RgbaSliceU8::new(
            &picture.rgba,
            (self.width as usize, self.height as usize),
        );
        let yuv = openh264::formats::YUVBuffer::from_rgb8_source(rgba);
        let stream = self
            .encoder
            .encode(&yuv)
            .map_err(|e| e.to_string())?
            .to_vec();
        let units = nal_units(&stream);
        if self.writer.is_none() {
            let sps = units
                .iter()
                .find(|n| n[0] & 0x1f == 7)
                .ok_or("the encoder gave no SPS")?;
            let pps = units
                .iter()
                .find(|n| n[0] & 0x1f == 8)
                .ok_or("the encoder gave no PPS")?;
            self.writer = Some(start_mp4(self.width, self.height, sps, pps)?);
        }
        let mut sample = Vec::with_capacity(stream.len() + 16);
        let mut is_sync = false;
        for n in units.iter().filter(|n| !matches!(n[0] & 0x1f, 7 | 8)) {
            is_sync |= n[0] & 0x1f == 5;
            sample.extend_from_slice(&(n.len() as u32).to_be_bytes());
            sample.extend_from_slice(n);
        }
        let writer = self.writer.as_mut().expect("started above");
        writer
            .write_sample(
                1,
                &mp4::Mp4Sample {
                    start_time: self.frames * u64::from(self.frame_ticks),
                    duration: self.frame_ticks,
                    rendering_offset: 0,
                    is_sync,
                    bytes: sample.into(),
                },
            )
            .map_err(|e| e.to_string())?;
        self.frames += 1;
        Ok(())
    }

    /// The finished file.
    pub fn finish(self) -> Result<Vec<u8>, String> {
        let mut writer = self.writer.ok_or("an MP4 needs at least one picture")?;
        writer.write_end().map_err(|e| e.to_string())?;
        Ok(writer.into_writer().into_inner())
    }
}

fn start_mp4(
    width: u32,
    height: u32,
    sps: &[u8],
    pps: &[u8],
) -> Result<mp4::Mp4Writer<std::io::Cursor<Vec<u8>>>, String> {
    let brand = |s: &str| s.parse::<mp4::FourCC>().map_err(|e| e.to_string());
    let config = mp4::Mp4Config {
        major_brand: brand("isom")?,
        minor_version: 512,
        compatible_brands: vec![
            brand("isom")?,
            brand("iso2")?,
            brand("avc1")?,
            brand("mp41")?,
        ],
        timescale: 1000,
    };
    let mut writer = mp4::Mp4Writer::write_start(std::io::Cursor::new(Vec::new()), &config)
        .map_err(|e| e.to_string())?;
    writer
        .add_track(&mp4::TrackConfig {
            track_type: mp4::TrackType::Video,
            timescale: TIMESCALE,
            language: "und".into(),
            media_conf: mp4::MediaConfig::AvcConfig(mp4::AvcConfig {
                width: width as u16,
                height: height as u16,
                seq_param_set: sps.to_vec(),
                pic_param_set: pps.to_vec(),
            }),
        })
        .map_err(|e| e.to_string())?;
    Ok(writer)
}

/// The NAL units of an Annex B byte stream (split at `00 00 01` and `00 00 00 01` start
/// codes), without their start codes.
pub fn nal_units(stream: &[u8]) -> Vec<&[u8]> {
    let mut starts = Vec::new();
    let mut i = 0;
    while i + 3 <= stream.len() {
        if stream[i] == 0 && stream[i + 1] == 0 && stream[i + 2] == 1 {
            starts.push(i + 3);
            i += 3;
        } else {
            i += 1;
        }
    }
    starts
        .iter()
        .enumerate()
        .map(|(k, &s)| {
            let mut end = starts.get(k + 1).map_or(stream.len(), |&next| next - 3);
            // a four-byte start code leaves one more zero before the next unit
            while end > s && stream[end - 1] == 0 && k + 1 < starts.len() {
                end -= 1;
            }
            &stream[s..end]
        })
        .filter(|n| !n.is_empty())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::nal_units;

    #[test]
    fn splits_annex_b() {
        let s = [
            0, 0, 0, 1, 0x67, 1, 2, 0, 0, 1, 0x68, 3, 0, 0, 0, 1, 0x65, 4, 5,
        ];
        let units = nal_units(&s);
        assert_eq!(
            units,
            vec![&[0x67, 1, 2][..], &[0x68, 3][..], &[0x65, 4, 5][..]]
        );
    }
}
