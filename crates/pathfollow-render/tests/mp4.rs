//! MP4 output: the file reads back with the `mp4` crate (one H.264 track, every picture a
//! sample, the size asked) and its first picture decodes (OpenH264) to what was rendered.
#![cfg(feature = "mp4")]

mod common;

use pathfollow_core::frames::{EveryMethod, FrameOptions, Method};
use pathfollow_core::{Path, builtin};
use pathfollow_io::Model;
use pathfollow_render::encode::Mp4Writer;
use pathfollow_render::{Prepared, SceneBuilder, SceneOptions};

#[test]
fn mp4_reads_back_and_decodes_to_the_picture() {
    let Some(mut r) = common::renderer() else {
        return;
    };
    let path = Path::new(builtin::spiral());
    let model = Model::builtin_plane().mesh.centred_and_scaled(6.0);
    let options = SceneOptions {
        methods: vec![Method::Rmf],
        ..SceneOptions::default()
    };
    let methods = EveryMethod::new(&path, &FrameOptions::default());
    let prepared = Prepared {
        methods: &methods,
        along: None,
        flips: &[],
    };
    let b = SceneBuilder::new(prepared, std::sync::Arc::new(model.clone()), options);
    let (w, h) = (320, 240);
    let camera = b.default_camera(f64::from(w) / f64::from(h));
    let pictures: Vec<_> = (0..5)
        .map(|k| common::picture(&mut r, &b.scene_at(k as f64 * 2.0, camera, (w, h)), w, h))
        .collect();
    let mut writer = Mp4Writer::new(w, h, 10.0).unwrap();
    for p in &pictures {
        writer.add(p).unwrap();
    }
    let bytes = writer.finish().unwrap();

    let size = bytes.len() as u64;
    let mut reader = mp4::Mp4Reader::read_header(std::io::Cursor::new(bytes), size).unwrap();
    assert_eq!(reader.tracks().len(), 1);
    let track = reader.tracks().get(&1).unwrap();
    assert_eq!((track.width(), track.height()), (w as u16, h as u16));
    assert_eq!(track.sample_count(), 5);
    let sps = track.sequence_parameter_set().unwrap().to_vec();
    let pps = track.picture_parameter_set().unwrap().to_vec();
    let sample = reader.read_sample(1, 1).unwrap().unwrap();
    assert!(sample.is_sync, "the first picture is a key frame");

    // back to Annex B: start codes before SPS, PPS and each length-prefixed unit
    let mut annex_b = Vec::new();
    for unit in [&sps[..], &pps[..]] {
        annex_b.extend_from_slice(&[0, 0, 0, 1]);
        annex_b.extend_from_slice(unit);
    }
    let data = &sample.bytes[..];
    let mut i = 0;
    while i + 4 <= data.len() {
        let n = u32::from_be_bytes([data[i], data[i + 1], data[i + 2], data[i + 3]]) as usize;
        annex_b.extend_from_slice(&[0, 0, 0, 1]);
        annex_b.extend_from_slice(&data[i + 4..i + 4 + n]);
        i += 4 + n;
    }
    let mut decoder = openh264::decoder::Decoder::new().unwrap();
    let yuv = decoder.decode(&annex_b).unwrap().expect("a picture");
    let mut rgb = vec![0u8; (w * h * 3) as usize];
    assert_eq!(
        openh264::formats::YUVSource::dimensions(&yuv),
        (w as usize, h as usize)
    );
    yuv.write_rgb8(&mut rgb);
    let original = &pictures[0].rgba;
    let diff: f64 = rgb
        .chunks(3)
        .zip(original.chunks(4))
        .map(|(a, b)| {
            (0..3)
                .map(|k| (a[k] as f64 - b[k] as f64).abs())
                .sum::<f64>()
        })
        .sum::<f64>()
        / (f64::from(w * h) * 3.0);
    assert!(diff < 6.0, "mean difference {diff:.2} of 255");
}
