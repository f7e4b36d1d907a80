use std::path::PathBuf;

/// Everything that can go wrong when drawing or writing images.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error("invalid {field} = {value}: {reason}")]
    InvalidParameter {
        field: &'static str,
        value: String,
        reason: &'static str,
    },
    #[error("I/O error on {path}: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("PNG encoding failed for {path}: {message}")]
    Png { path: PathBuf, message: String },
    #[error("GIF encoding failed: {0}")]
    Gif(String),
    #[error(
        "ffmpeg not found on PATH; PNG frames are in {frames_dir} \
         (install ffmpeg, e.g. apt-get install ffmpeg)"
    )]
    FfmpegNotFound { frames_dir: PathBuf },
    #[error("ffmpeg failed ({status}); PNG frames are in {frames_dir}; ffmpeg said: {stderr}")]
    FfmpegFailed {
        status: String,
        frames_dir: PathBuf,
        stderr: String,
    },
}

impl RenderError {
    pub(crate) fn invalid(field: &'static str, value: f32, reason: &'static str) -> Self {
        RenderError::InvalidParameter {
            field,
            value: value.to_string(),
            reason,
        }
    }

    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        RenderError::Io {
            path: path.into(),
            source,
        }
    }
}

/// `value` must be finite and > 0.
pub(crate) fn check_positive(field: &'static str, value: f32) -> Result<(), RenderError> {
    if value > 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(RenderError::invalid(field, value, "must be finite and > 0"))
    }
}

/// `value` must be finite and >= 0.
pub(crate) fn check_non_negative(field: &'static str, value: f32) -> Result<(), RenderError> {
    if value >= 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(RenderError::invalid(
            field,
            value,
            "must be finite and >= 0",
        ))
    }
}
