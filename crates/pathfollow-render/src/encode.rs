//! Pictures to files: PNG, animated GIF (each frame quantized to its own 256-colour palette
//! by the `gif` crate's NeuQuant) and H.264 MP4 (OpenH264 and the `mp4` muxer). Errors are
//! one [`EncodeError`].

use thiserror::Error;

use crate::gpu::Picture;

/// Why a picture or an animation cannot be encoded.
#[derive(Debug, Error)]
pub enum EncodeError {
    /// The PNG encoder failed.
    #[error("cannot encode the PNG: {0}")]
    Png(#[from] image::ImageError),
    /// The GIF encoder failed.
    #[error("cannot encode the GIF: {0}")]
    Gif(#[from] gif::EncodingError),
    /// The H.264 encoder failed.
    #[cfg(feature = "mp4")]
    #[error("cannot encode the H.264 video: {0}")]
    H264(#[from] openh264::Error),
    /// The MP4 muxer failed.
    #[cfg(feature = "mp4")]
    #[error("cannot write the MP4: {0}")]
    Mp4(#[from] mp4::Error),
    /// An MP4 of an odd width or height (H.264's 4:2:0 colour needs even sizes).
    #[error("an MP4 needs an even width and height, not {width}x{height}")]
    OddSize {
        /// The width asked for, pixels.
        width: u32,
        /// The height asked for, pixels.
        height: u32,
    },
    /// A picture of another size than the animation's first.
    #[error("every picture of an animation must have the same size")]
    SizeChanged,
    /// The H.264 encoder gave no parameter sets (SPS and PPS) with its first picture.
    #[error("the H.264 encoder gave no {0} with its first picture")]
    NoParameterSet(&'static str),
    /// An animation finished without a picture.
    #[error("an animation needs at least one picture")]
    Empty,
}

/// NeuQuant's sampling speed for GIF palettes: 1 (best) to 30 (fastest); 25 is nearly
/// three times faster than the `gif` crate's default of 10, with no difference that shows on
/// these flat-shaded scenes.
const GIF_QUANTIZER_SPEED: i32 = 25;

/// GIF frame delays are hundredths of a second, at least 2 (browsers slow shorter ones).
const GIF_MIN_DELAY_CS: f64 = 2.0;

#[cfg(feature = "mp4")]
/// The H.264 bit rate, bits per second: 4 per pixel of one picture, at least 500 kbit/s.
const MP4_BITS_PER_PIXEL: u32 = 4;
#[cfg(feature = "mp4")]
const MP4_MIN_BITRATE: u32 = 500_000;

#[cfg(feature = "mp4")]
/// The MP4 movie header's clock, ticks per second (the video track runs on [`TIMESCALE`]).
const MOVIE_TIMESCALE: u32 = 1000;

#[cfg(feature = "mp4")]
/// The `minor_version` of the `ftyp` box, as ffmpeg writes it for `isom`.
const MP4_MINOR_VERSION: u32 = 512;

#[cfg(feature = "mp4")]
/// H.264 NAL unit types (ITU-T H.264 Table 7-1): an IDR slice, the sequence and the
/// picture parameter sets.
const NAL_IDR: u8 = 5;
#[cfg(feature = "mp4")]
const NAL_SPS: u8 = 7;
#[cfg(feature = "mp4")]
const NAL_PPS: u8 = 8;

#[cfg(feature = "mp4")]
/// The NAL unit type: the low five bits of its first byte.
fn nal_type(unit: &[u8]) -> u8 {
    unit[0] & 0x1f
}

/// A picture as PNG bytes.
///
/// # Errors
///
/// [`EncodeError::Png`] where the encoder fails.
pub fn png(picture: &Picture) -> Result<Vec<u8>, EncodeError> {
    let mut out = Vec::new();
    let encoder = image::codecs::png::PngEncoder::new(&mut out);
    image::ImageEncoder::write_image(
        encoder,
        &picture.rgba,
        picture.width,
        picture.height,
        image::ExtendedColorType::Rgba8,
    )?;
    Ok(out)
}

/// Builds an animated GIF frame by frame.
pub struct GifWriter {
    encoder: gif::Encoder<Vec<u8>>,
    delay_cs: u16,
}

impl GifWriter {
    /// A looping GIF of `width x height` at `fps` frames per second (GIF delays are in
    /// hundredths of a second, so the rate is rounded to that).
    ///
    /// # Errors
    ///
    /// [`EncodeError::Gif`] where the encoder cannot start.
    pub fn new(width: u16, height: u16, fps: f64) -> Result<GifWriter, EncodeError> {
        let mut encoder = gif::Encoder::new(Vec::new(), width, height, &[])?;
        encoder.set_repeat(gif::Repeat::Infinite)?;
        let delay_cs = (100.0 / fps).round().clamp(GIF_MIN_DELAY_CS, 65535.0) as u16;
        Ok(GifWriter { encoder, delay_cs })
    }

    /// Adds one frame.
    ///
    /// # Errors
    ///
    /// [`EncodeError::Gif`] where the encoder fails.
    pub fn add(&mut self, picture: &Picture) -> Result<(), EncodeError> {
        let mut rgba = picture.rgba.clone();
        let mut frame = gif::Frame::from_rgba_speed(
            picture.width as u16,
            picture.height as u16,
            &mut rgba,
            GIF_QUANTIZER_SPEED,
        );
        frame.delay = self.delay_cs;
        Ok(self.encoder.write_frame(&frame)?)
    }

    /// The finished file.
    ///
    /// # Errors
    ///
    /// [`EncodeError::Gif`] where the encoder fails.
    pub fn finish(self) -> Result<Vec<u8>, EncodeError> {
        Ok(self.encoder.into_inner()?)
    }
}

#[cfg(feature = "mp4")]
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

#[cfg(feature = "mp4")]
/// The 90 kHz clock of MP4 video tracks.
const TIMESCALE: u32 = 90_000;

#[cfg(feature = "mp4")]
impl Mp4Writer {
    /// An MP4 of `width x height` (both even) at `fps` pictures per second.
    ///
    /// # Errors
    ///
    /// [`EncodeError::OddSize`] for an odd width or height, [`EncodeError::H264`] where the
    /// encoder cannot start.
    pub fn new(width: u32, height: u32, fps: f64) -> Result<Mp4Writer, EncodeError> {
        if !width.is_multiple_of(2) || !height.is_multiple_of(2) {
            return Err(EncodeError::OddSize { width, height });
        }
        let config = openh264::encoder::EncoderConfig::new()
            .max_frame_rate(openh264::encoder::FrameRate::from_hz(fps as f32))
            .bitrate(openh264::encoder::BitRate::from_bps(
                (width * height * MP4_BITS_PER_PIXEL).max(MP4_MIN_BITRATE),
            ));
        let encoder = openh264::encoder::Encoder::with_api_config(
            openh264::OpenH264API::from_source(),
            config,
        )?;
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
    ///
    /// # Errors
    ///
    /// [`EncodeError::SizeChanged`] for a picture of another size; encoder and muxer
    /// failures.
    pub fn add(&mut self, picture: &Picture) -> Result<(), EncodeError> {
        if (picture.width, picture.height) != (self.width, self.height) {
            return Err(EncodeError::SizeChanged);
        }
        let rgba = openh264::formats::RgbaSliceU8::new(
            &picture.rgba,
            (self.width as usize, self.height as usize),
        );
        let yuv = openh264::formats::YUVBuffer::from_rgb8_source(rgba);
        let stream = self.encoder.encode(&yuv)?.to_vec();
        let units = nal_units(&stream);
        if self.writer.is_none() {
            let sps = units
                .iter()
                .find(|n| nal_type(n) == NAL_SPS)
                .ok_or(EncodeError::NoParameterSet("SPS"))?;
            let pps = units
                .iter()
                .find(|n| nal_type(n) == NAL_PPS)
                .ok_or(EncodeError::NoParameterSet("PPS"))?;
            self.writer = Some(start_mp4(self.width, self.height, sps, pps)?);
        }
        let mut sample = Vec::with_capacity(stream.len() + 16);
        let mut is_sync = false;
        for n in units
            .iter()
            .filter(|n| !matches!(nal_type(n), NAL_SPS | NAL_PPS))
        {
            is_sync |= nal_type(n) == NAL_IDR;
            sample.extend_from_slice(&(n.len() as u32).to_be_bytes());
            sample.extend_from_slice(n);
        }
        let writer = self.writer.as_mut().expect("started above");
        writer.write_sample(
            1,
            &mp4::Mp4Sample {
                start_time: self.frames * u64::from(self.frame_ticks),
                duration: self.frame_ticks,
                rendering_offset: 0,
                is_sync,
                bytes: sample.into(),
            },
        )?;
        self.frames += 1;
        Ok(())
    }

    /// The finished file.
    ///
    /// # Errors
    ///
    /// [`EncodeError::Empty`] without a picture; muxer failures.
    pub fn finish(self) -> Result<Vec<u8>, EncodeError> {
        let mut writer = self.writer.ok_or(EncodeError::Empty)?;
        writer.write_end()?;
        Ok(writer.into_writer().into_inner())
    }
}

#[cfg(feature = "mp4")]
fn start_mp4(
    width: u32,
    height: u32,
    sps: &[u8],
    pps: &[u8],
) -> Result<mp4::Mp4Writer<std::io::Cursor<Vec<u8>>>, EncodeError> {
    let brand = |s: &[u8; 4]| mp4::FourCC::from(*s);
    let config = mp4::Mp4Config {
        major_brand: brand(b"isom"),
        minor_version: MP4_MINOR_VERSION,
        compatible_brands: vec![
            brand(b"isom"),
            brand(b"iso2"),
            brand(b"avc1"),
            brand(b"mp41"),
        ],
        timescale: MOVIE_TIMESCALE,
    };
    let mut writer = mp4::Mp4Writer::write_start(std::io::Cursor::new(Vec::new()), &config)?;
    writer.add_track(&mp4::TrackConfig {
        track_type: mp4::TrackType::Video,
        timescale: TIMESCALE,
        language: "und".into(),
        media_conf: mp4::MediaConfig::AvcConfig(mp4::AvcConfig {
            width: width as u16,
            height: height as u16,
            seq_param_set: sps.to_vec(),
            pic_param_set: pps.to_vec(),
        }),
    })?;
    Ok(writer)
}

/// The NAL units of an Annex B byte stream (split at `00 00 01` and `00 00 00 01` start
/// codes), without their start codes.
#[must_use]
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
