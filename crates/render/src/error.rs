//! The renderer's one error type: the GPU's failures, and the scene model's errors kept whole.

/// Everything that can go wrong while opening a GPU, uploading a scene or rendering it.
///
/// Errors of the scene model (a scene file, its assets, an encoder) arrive as
/// [`Error::Scene`] with the scene crate's error unchanged inside, so messages and
/// [`is_bad_input`](Error::is_bad_input) read the same whichever crate raised them.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Reading the scene or the files it names, or encoding an image, failed.
    #[error(transparent)]
    Scene(#[from] gonio_scene::Error),
    /// No graphics adapter is available.
    #[error(
        "no graphics adapter found{backend}: install a Vulkan driver (on Debian: \
         `apt-get install mesa-vulkan-drivers`, which provides the lavapipe software renderer) \
         or set WGPU_BACKEND to a backend this machine has (vulkan, gl, metal, dx12)"
    )]
    NoAdapter {
        /// A note on the backends asked for, e.g. " for WGPU_BACKEND=vulkan", or empty.
        backend: String,
        /// wgpu's reason.
        #[source]
        source: wgpu::RequestAdapterError,
    },
    /// The adapter refused to open a device.
    #[error("cannot open the graphics adapter: {source}")]
    Device {
        /// wgpu's reason.
        #[source]
        source: wgpu::RequestDeviceError,
    },
    /// A GPU operation (waiting for the device, mapping a read-back buffer) failed.
    #[error("GPU error while {what}: {source}")]
    Gpu {
        /// What the renderer was doing, e.g. "waiting for the GPU".
        what: &'static str,
        /// wgpu's reason.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// The GPU ran out of memory while running submitted work.
    #[error(
        "the GPU ran out of memory: render a smaller image, or lower `[render] shadow_map_size` \
         or the number of shadowed lights ({source})"
    )]
    GpuOutOfMemory {
        /// wgpu's report.
        #[source]
        source: wgpu::Error,
    },
    /// The GPU device was lost (driver reset, GPU removed, or destroyed).
    #[error("the GPU device was lost ({reason:?}): {message}")]
    DeviceLost {
        /// wgpu's reason.
        reason: wgpu::DeviceLostReason,
        /// The driver's message.
        message: String,
    },
    /// An argument given by the caller (not a file) is out of range.
    #[error("invalid {what}: {message}")]
    Invalid {
        /// The argument.
        what: String,
        /// What was expected.
        message: String,
    },
}

impl Error {
    /// A [`Error::Gpu`] from what was being done and wgpu's error.
    pub(crate) fn gpu(
        what: &'static str,
        e: impl std::error::Error + Send + Sync + 'static,
    ) -> Error {
        Error::Gpu {
            what,
            source: Box::new(e),
        }
    }
}

impl Error {
    /// True for errors caused by the user's input (scene file, assets, arguments), as opposed to
    /// the machine (no adapter, GPU failure). The CLI maps these to exit codes 2 and 1.
    pub fn is_bad_input(&self) -> bool {
        match self {
            Error::Scene(e) => e.is_bad_input(),
            Error::Invalid { .. } => true,
            _ => false,
        }
    }
}
