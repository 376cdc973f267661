//! `pathfollow render` as a user runs it: the files it writes and its errors.

mod common;

use common::{pathfollow, with_renderer as render};

#[test]
fn one_png_of_the_asked_size() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("a.png");
    let Some(o) = render(&[
        "render",
        "--size",
        "320x200",
        "--at",
        "2.5",
        "--out",
        out.to_str().unwrap(),
    ]) else {
        return;
    };
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let img = image::open(&out).unwrap();
    assert_eq!((img.width(), img.height()), (320, 200));
}

#[test]
fn gif_and_sequence() {
    let dir = tempfile::tempdir().unwrap();
    let gif_path = dir.path().join("a.gif");
    let Some(o) = render(&[
        "render",
        "--size",
        "160x120",
        "--frames",
        "4",
        "--out",
        gif_path.to_str().unwrap(),
    ]) else {
        return;
    };
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options
        .read_info(std::fs::File::open(&gif_path).unwrap())
        .unwrap();
    let mut frames = Vec::new();
    while let Some(f) = decoder.read_next_frame().unwrap() {
        frames.push(f.buffer.to_vec());
    }
    assert_eq!(frames.len(), 4);
    assert_ne!(frames[0], frames[3], "the object moves");
    let pattern = dir.path().join("f%03d.png");
    let o = pathfollow(&[
        "render",
        "--size",
        "160x120",
        "--frames",
        "3",
        "--out",
        pattern.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    for k in 0..3 {
        assert!(dir.path().join(format!("f{k:03}.png")).is_file());
    }
    // the same inputs give the same file
    let again = dir.path().join("b.gif");
    pathfollow(&[
        "render",
        "--size",
        "160x120",
        "--frames",
        "4",
        "--out",
        again.to_str().unwrap(),
    ]);
    assert_eq!(
        std::fs::read(&gif_path).unwrap(),
        std::fs::read(&again).unwrap()
    );
}

#[test]
fn mp4_of_the_asked_frames() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("a.mp4");
    let Some(o) = render(&[
        "render",
        "--size",
        "160x120",
        "--frames",
        "6",
        "--fps",
        "12",
        "--out",
        out.to_str().unwrap(),
    ]) else {
        return;
    };
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let bytes = std::fs::read(&out).unwrap();
    assert_eq!(&bytes[4..8], b"ftyp");
    let size = bytes.len() as u64;
    let reader = mp4::Mp4Reader::read_header(std::io::Cursor::new(bytes), size).unwrap();
    let track = reader.tracks().get(&1).unwrap();
    assert_eq!(
        (track.width(), track.height(), track.sample_count()),
        (160, 120, 6)
    );
    assert!(
        (track.frame_rate() - 12.0).abs() < 0.01,
        "{}",
        track.frame_rate()
    );
}

#[test]
fn render_errors_are_clear() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (args, message) in [
        (
            vec!["--size", "321x240", "--frames", "2", "--out", "a.mp4"],
            "an MP4 needs an even width and height",
        ),
        (
            vec!["--out", "a.bmp"],
            "the output must end in .png, %04d.png, .gif or .mp4",
        ),
        (
            vec!["--at", "12", "--out", "a.png"],
            "--at 12 is outside the path: u runs from 0 to 9",
        ),
        (
            vec!["--frames", "3", "--out", "a.png"],
            "--frames makes an animation",
        ),
        (
            vec!["--size", "0x10", "--out", "a.png"],
            "expected 1 to 8192 pixels a side",
        ),
    ] {
        let mut full = vec!["render"];
        let joined: Vec<String> = args
            .iter()
            .map(|a| {
                if a.starts_with("a.") {
                    d.join(a).display().to_string()
                } else {
                    a.to_string()
                }
            })
            .collect();
        full.extend(joined.iter().map(String::as_str));
        let Some(o) = render(&full) else { return };
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(message), "{args:?}: {err}");
    }
    assert_eq!(std::fs::read_dir(d).unwrap().count(), 0, "no file written");
}
