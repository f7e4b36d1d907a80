//! PNG, GIF and ffmpeg output.

use std::ffi::OsString;
use std::path::PathBuf;

use glam::Vec2;
use shoal_render::{
    encode_mp4_with_ffmpeg_on_path, frame_path, pixel, render, save_png, Camera, Frame, GifWriter,
    Overlay, ParticleLayer, Pixmap, PngSequence, RenderError, RenderStyle,
};

/// A fresh scratch folder under the target dir (no tempfile dependency needed).
fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Frame `k` of a particle moving right: frames differ, so the encoder cannot merge them.
fn frame(k: usize) -> Pixmap {
    let f = Frame {
        particles: ParticleLayer {
            positions: vec![Vec2::new(-2.0 + k as f32, 0.0)],
            velocities: vec![Vec2::new(0.3, 0.0)],
            radius: 0.3,
            ..ParticleLayer::default()
        },
        time: k as f32 * 0.1,
        ..Frame::default()
    };
    let cam = Camera::new(Vec2::ZERO, 6.0, (60, 40)).unwrap();
    let style = RenderStyle {
        overlay: Overlay::none(),
        ..RenderStyle::default()
    };
    render(&f, &cam, &style).unwrap()
}

#[test]
fn gif_of_n_frames_decodes_to_n_frames() {
    let dir = scratch("gif_n_frames");
    let path = dir.join("anim.gif");
    let n = 5;
    let mut gif = GifWriter::create(&path, 60, 40, 4).unwrap();
    for k in 0..n {
        gif.add_frame(&frame(k)).unwrap();
    }
    assert_eq!(gif.frames_written(), n);
    gif.finish().unwrap();

    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut dec = opts.read_info(std::fs::File::open(&path).unwrap()).unwrap();
    assert_eq!((dec.width(), dec.height()), (60, 40));
    let mut count = 0;
    while let Some(f) = dec.read_next_frame().unwrap() {
        assert_eq!(f.delay, 4);
        count += 1;
    }
    assert_eq!(count, n);
}

#[test]
fn gif_rejects_a_frame_of_the_wrong_size() {
    let dir = scratch("gif_wrong_size");
    let mut gif = GifWriter::create(dir.join("a.gif"), 30, 30, 4).unwrap();
    let err = gif.add_frame(&frame(0)).unwrap_err();
    assert!(err.to_string().contains("60x40"), "{err}");
}

#[test]
fn png_round_trips() {
    let dir = scratch("png_round_trip");
    let img = frame(2);
    let path = dir.join("sub/folder/f.png");
    save_png(&img, &path).unwrap();
    let back = Pixmap::load_png(&path).unwrap();
    assert_eq!(back.data(), img.data());
    assert_eq!(pixel(&back, 30, 20), pixel(&img, 30, 20));
}

#[test]
fn missing_ffmpeg_gives_a_clear_error_naming_the_frames() {
    let dir = scratch("ffmpeg_missing");
    let frames = dir.join("frames");
    for k in 0..3 {
        save_png(&frame(k), frame_path(&frames, k)).unwrap();
    }
    // A PATH holding only an empty folder: no ffmpeg there whatever this machine has.
    let empty = dir.join("empty_bin");
    std::fs::create_dir_all(&empty).unwrap();
    let path_var = OsString::from(empty.as_os_str());
    let err =
        encode_mp4_with_ffmpeg_on_path(&path_var, &frames, 25.0, dir.join("out.mp4")).unwrap_err();
    assert!(matches!(err, RenderError::FfmpegNotFound { .. }), "{err:?}");
    let msg = err.to_string();
    assert!(msg.starts_with("ffmpeg not found on PATH"), "{msg}");
    assert!(msg.contains(&frames.display().to_string()), "{msg}");
    assert!(msg.contains("apt-get install ffmpeg"), "{msg}");
}

#[test]
fn ffmpeg_wants_frames_and_a_positive_rate() {
    let dir = scratch("ffmpeg_inputs");
    let err = encode_mp4_with_ffmpeg_on_path(&OsString::new(), &dir, 25.0, dir.join("o.mp4"))
        .unwrap_err();
    assert!(err.to_string().contains("frames_dir"), "{err}");
    let err =
        encode_mp4_with_ffmpeg_on_path(&OsString::new(), &dir, 0.0, dir.join("o.mp4")).unwrap_err();
    assert!(err.to_string().contains("fps"), "{err}");
}

#[test]
fn png_sequence_numbers_frames_and_clears_stale_ones() {
    let dir = scratch("png_sequence");
    let mut seq = PngSequence::create(&dir).unwrap();
    for k in 0..4 {
        seq.push(&frame(k)).unwrap();
    }
    assert!(frame_path(&dir, 3).is_file());
    // A new, shorter sequence in the same folder must not inherit frame 3.
    let mut seq = PngSequence::create(&dir).unwrap();
    seq.push(&frame(0)).unwrap();
    assert_eq!(seq.len(), 1);
    assert!(frame_path(&dir, 0).is_file());
    assert!(!frame_path(&dir, 1).exists() && !frame_path(&dir, 3).exists());
}

#[test]
fn gif_frame_keeps_the_rendered_colours() {
    let dir = scratch("gif_colours");
    let path = dir.join("one.gif");
    let img = frame(2);
    let mut gif = GifWriter::create(&path, 60, 40, 4).unwrap();
    gif.set_quantizer_speed(1).unwrap();
    gif.add_frame(&img).unwrap();
    gif.finish().unwrap();
    let mut opts = gif::DecodeOptions::new();
    opts.set_color_output(gif::ColorOutput::RGBA);
    let mut dec = opts.read_info(std::fs::File::open(&path).unwrap()).unwrap();
    let f = dec.read_next_frame().unwrap().unwrap();
    // The particle sits at world (0, 0) = pixel (30, 20); background at the corner.
    for (x, y) in [(30u32, 20u32), (2, 2)] {
        let want = pixel(&img, x, y).unwrap();
        let k = ((y * 60 + x) * 4) as usize;
        let got = shoal_render::Rgba::new(f.buffer[k], f.buffer[k + 1], f.buffer[k + 2], 255);
        // A 60x40 frame has well under 256 colours, so the palette is exact up to
        // NeuQuant's rounding: 12 summed levels is a loose bound that still catches swapped
        // channels or premultiplied output.
        assert!(got.distance(want) <= 12, "({x}, {y}): {got:?} vs {want:?}");
    }
}
