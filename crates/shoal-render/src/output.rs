//! Writing images: PNG files, streaming animated GIFs, and MP4 through an external ffmpeg.

use std::ffi::{OsStr, OsString};
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::process::Command;

use tiny_skia::Pixmap;

use crate::error::{check_positive, RenderError};

fn ensure_parent(path: &Path) -> Result<(), RenderError> {
    match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => {
            std::fs::create_dir_all(dir).map_err(|e| RenderError::io(dir, e))
        }
        _ => Ok(()),
    }
}

/// Write `pixmap` as a PNG, creating parent folders as needed.
pub fn save_png(pixmap: &Pixmap, path: impl AsRef<Path>) -> Result<(), RenderError> {
    let path = path.as_ref();
    ensure_parent(path)?;
    pixmap.save_png(path).map_err(|e| RenderError::Png {
        path: path.to_path_buf(),
        message: e.to_string(),
    })
}

/// The file name of frame `index` in a numbered PNG sequence, as [`encode_mp4_with_ffmpeg`]
/// reads it: `dir/frame_000042.png`.
pub fn frame_path(dir: impl AsRef<Path>, index: usize) -> PathBuf {
    dir.as_ref().join(format!("frame_{index:06}.png"))
}

/// The ffmpeg input pattern matching [`frame_path`].
const FRAME_PATTERN: &str = "frame_%06d.png";

/// A numbered PNG sequence in one folder (`frame_000000.png`, ...), the input of
/// [`encode_mp4_with_ffmpeg`]: write frames as a run goes, encode at the end.
pub struct PngSequence {
    dir: PathBuf,
    next: usize,
}

impl PngSequence {
    /// Use `dir` (created if missing) for a new sequence. Frames left there by an earlier
    /// sequence are deleted, so a shorter run never picks up a longer run's tail.
    pub fn create(dir: impl AsRef<Path>) -> Result<Self, RenderError> {
        let dir = dir.as_ref().to_path_buf();
        std::fs::create_dir_all(&dir).map_err(|e| RenderError::io(&dir, e))?;
        for entry in std::fs::read_dir(&dir).map_err(|e| RenderError::io(&dir, e))? {
            let path = entry.map_err(|e| RenderError::io(&dir, e))?.path();
            let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
            if name.starts_with("frame_") && name.ends_with(".png") {
                std::fs::remove_file(&path).map_err(|e| RenderError::io(&path, e))?;
            }
        }
        Ok(PngSequence { dir, next: 0 })
    }

    /// Write the next frame; returns its path.
    pub fn push(&mut self, pixmap: &Pixmap) -> Result<PathBuf, RenderError> {
        let path = frame_path(&self.dir, self.next);
        save_png(pixmap, &path)?;
        self.next += 1;
        Ok(path)
    }

    /// Frames written so far.
    pub fn len(&self) -> usize {
        self.next
    }

    pub fn is_empty(&self) -> bool {
        self.next == 0
    }

    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// [`encode_mp4_with_ffmpeg`] on this sequence.
    pub fn encode_mp4(&self, fps: f32, out: impl AsRef<Path>) -> Result<PathBuf, RenderError> {
        encode_mp4_with_ffmpeg(&self.dir, fps, out)
    }
}

/// An animated GIF written one frame at a time: memory stays at one frame's pixels however
/// long the animation, since each frame is quantised and written as it arrives.
///
/// Colours are reduced to 256 per frame by NeuQuant (`quantizer_speed` 1 = best, 30 =
/// fastest; default 10). The animation loops forever.
pub struct GifWriter {
    encoder: gif::Encoder<BufWriter<File>>,
    path: PathBuf,
    width: u16,
    height: u16,
    delay_cs: u16,
    quantizer_speed: i32,
    rgba: Vec<u8>,
    frames: usize,
}

impl GifWriter {
    /// Start a GIF at `path` of `width` x `height` px, showing each frame for `delay_cs`
    /// hundredths of a second (GIF's unit; viewers treat values below 2 as slow, so use 2 or
    /// more: 4 = 25 fps). See [`GifWriter::delay_for_fps`].
    pub fn create(
        path: impl AsRef<Path>,
        width: u32,
        height: u32,
        delay_cs: u16,
    ) -> Result<Self, RenderError> {
        let path = path.as_ref().to_path_buf();
        let (w, h) = (gif_dim("width", width)?, gif_dim("height", height)?);
        if delay_cs == 0 {
            return Err(RenderError::invalid("delay_cs", 0.0, "must be >= 1"));
        }
        ensure_parent(&path)?;
        let file = File::create(&path).map_err(|e| RenderError::io(&path, e))?;
        let mut encoder = gif::Encoder::new(BufWriter::new(file), w, h, &[])
            .map_err(|e| RenderError::Gif(e.to_string()))?;
        encoder
            .set_repeat(gif::Repeat::Infinite)
            .map_err(|e| RenderError::Gif(e.to_string()))?;
        Ok(GifWriter {
            encoder,
            path,
            width: w,
            height: h,
            delay_cs,
            quantizer_speed: 10,
            rgba: Vec::with_capacity(width as usize * height as usize * 4),
            frames: 0,
        })
    }

    /// The GIF delay (centiseconds, >= 2) closest to `fps` frames per second.
    pub fn delay_for_fps(fps: f32) -> u16 {
        if fps.is_nan() || fps <= 0.0 {
            return 4;
        }
        (100.0 / fps).round().clamp(2.0, u16::MAX as f32) as u16
    }

    /// NeuQuant speed, 1 (best colours, slowest) to 30 (fastest).
    pub fn set_quantizer_speed(&mut self, speed: i32) -> Result<(), RenderError> {
        if !(1..=30).contains(&speed) {
            return Err(RenderError::invalid(
                "quantizer_speed",
                speed as f32,
                "must be in 1..=30",
            ));
        }
        self.quantizer_speed = speed;
        Ok(())
    }

    /// Append one frame; it must have the size given at creation.
    pub fn add_frame(&mut self, pixmap: &Pixmap) -> Result<(), RenderError> {
        if pixmap.width() != self.width as u32 || pixmap.height() != self.height as u32 {
            return Err(RenderError::InvalidParameter {
                field: "pixmap size",
                value: format!("{}x{}", pixmap.width(), pixmap.height()),
                reason: "every GIF frame must have the size given to GifWriter::create",
            });
        }
        self.rgba.clear();
        for p in pixmap.pixels() {
            let c = p.demultiply();
            self.rgba
                .extend_from_slice(&[c.red(), c.green(), c.blue(), c.alpha()]);
        }
        let mut frame = gif::Frame::from_rgba_speed(
            self.width,
            self.height,
            &mut self.rgba,
            self.quantizer_speed,
        );
        frame.delay = self.delay_cs;
        self.encoder
            .write_frame(&frame)
            .map_err(|e| RenderError::Gif(e.to_string()))?;
        self.frames += 1;
        Ok(())
    }

    /// Frames written so far.
    pub fn frames_written(&self) -> usize {
        self.frames
    }

    /// Write the trailer and flush; returns the file's path.
    pub fn finish(self) -> Result<PathBuf, RenderError> {
        let path = self.path;
        let mut w = self
            .encoder
            .into_inner()
            .map_err(|e| RenderError::Gif(e.to_string()))?;
        std::io::Write::flush(&mut w).map_err(|e| RenderError::io(&path, e))?;
        Ok(path)
    }
}

fn gif_dim(field: &'static str, v: u32) -> Result<u16, RenderError> {
    if v == 0 || v > u16::MAX as u32 {
        return Err(RenderError::invalid(
            field,
            v as f32,
            "GIF sides must be in 1..=65535 px",
        ));
    }
    Ok(v as u16)
}

/// Encode the PNG sequence `frames_dir/frame_000000.png, ...` (see [`frame_path`]) into an
/// H.264 MP4 at `out`, `fps` frames per second, with the `ffmpeg` found on `PATH`.
///
/// Without ffmpeg this returns [`RenderError::FfmpegNotFound`], whose message says where the
/// frames are and how to install ffmpeg: the frames stay usable either way.
pub fn encode_mp4_with_ffmpeg(
    frames_dir: impl AsRef<Path>,
    fps: f32,
    out: impl AsRef<Path>,
) -> Result<PathBuf, RenderError> {
    let path_var = std::env::var_os("PATH").unwrap_or_default();
    encode_mp4_with_ffmpeg_on_path(&path_var, frames_dir, fps, out)
}

/// [`encode_mp4_with_ffmpeg`] searching for ffmpeg in the given `PATH`-style list of folders
/// instead of the process's own (for tests, and for callers that ship their own ffmpeg).
pub fn encode_mp4_with_ffmpeg_on_path(
    path_var: &OsStr,
    frames_dir: impl AsRef<Path>,
    fps: f32,
    out: impl AsRef<Path>,
) -> Result<PathBuf, RenderError> {
    let frames_dir = frames_dir.as_ref();
    let out = out.as_ref();
    check_positive("fps", fps)?;
    if !frame_path(frames_dir, 0).is_file() {
        return Err(RenderError::InvalidParameter {
            field: "frames_dir",
            value: frames_dir.display().to_string(),
            reason: "holds no frame_000000.png (write frames with shoal_render::frame_path)",
        });
    }
    let Some(ffmpeg) = find_executable(path_var, "ffmpeg") else {
        return Err(RenderError::FfmpegNotFound {
            frames_dir: frames_dir.to_path_buf(),
        });
    };
    ensure_parent(out)?;
    let mut input = OsString::from(frames_dir.as_os_str());
    input.push(std::path::MAIN_SEPARATOR_STR);
    input.push(FRAME_PATTERN);
    let output = Command::new(&ffmpeg)
        .args(["-y", "-loglevel", "error", "-framerate"])
        .arg(format!("{fps}"))
        .arg("-i")
        .arg(&input)
        // H.264 in yuv420p needs even sides; pad by at most one pixel rather than fail.
        .args([
            "-vf",
            "pad=ceil(iw/2)*2:ceil(ih/2)*2",
            "-c:v",
            "libx264",
            "-pix_fmt",
            "yuv420p",
        ])
        .arg(out)
        .output()
        .map_err(|e| RenderError::io(&ffmpeg, e))?;
    if !output.status.success() {
        return Err(RenderError::FfmpegFailed {
            status: output.status.to_string(),
            frames_dir: frames_dir.to_path_buf(),
            stderr: String::from_utf8_lossy(&output.stderr).trim().to_string(),
        });
    }
    Ok(out.to_path_buf())
}

/// The first file called `name` (plus `.exe` on Windows) in the folders of `path_var`.
fn find_executable(path_var: &OsStr, name: &str) -> Option<PathBuf> {
    let file = format!("{name}{}", std::env::consts::EXE_SUFFIX);
    std::env::split_paths(path_var)
        .map(|dir| dir.join(&file))
        .find(|p| is_executable(p))
}

#[cfg(unix)]
fn is_executable(p: &Path) -> bool {
    use std::os::unix::fs::PermissionsExt;
    p.metadata()
        .map(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
        .unwrap_or(false)
}

#[cfg(not(unix))]
fn is_executable(p: &Path) -> bool {
    p.is_file()
}
