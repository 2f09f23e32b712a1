//! The plain choices every layer passes around (issue 34): each an enum with its names in one
//! table, `NAMES`, which both the scene reader (src/scene/load.rs) and the command line
//! (src/cli/choices.rs makes each a clap value) read, so a name is spelled once. No clap here:
//! the scene model, the renderers and the viewer name these without reaching up to the CLI.

/// An enum of plain choices, each with its name (the scene file's and the command line's) and a
/// help line.
macro_rules! choice {
    ($(#[$meta:meta])* pub enum $name:ident { $($(#[doc = $doc:literal])* $variant:ident = $text:literal,)* }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum $name {
            $($(#[doc = $doc])* $variant,)*
        }

        impl $name {
            /// Each value by its name, in the order the help lists them.
            pub const NAMES: &'static [(&'static str, $name)] = &[$(($text, $name::$variant)),*];
            /// Every value, in that order.
            pub const ALL: &'static [$name] = &[$($name::$variant),*];

            pub fn name(self) -> &'static str {
                match self {
                    $($name::$variant => $text,)*
                }
            }

            /// Its doc comment as one line ("" where it has none), for the command line's help.
            pub fn help(self) -> &'static str {
                match self {
                    $($name::$variant => concat!($($doc),*).trim_ascii(),)*
                }
            }
        }
    };
}

choice! {
    /// Which renderer draws the frame.
    pub enum BackendChoice {
        /// The GPU kernel on a GPU; the CPU reference where the only Vulkan device is a CPU driver
        /// (lavapipe) or none exists (docs/auto-backend.md).
        Auto = "auto",
        Gpu = "gpu",
        Cpu = "cpu",
    }
}

choice! {
    /// The working precision of a render.
    pub enum Precision {
        F32 = "f32",
        F64 = "f64",
    }
}

choice! {
    /// How rays find the primitives they hit: through the BVH (the default), by testing every
    /// primitive (kept for tests and the bench; the images are the same), or through the device's
    /// acceleration structures and ray queries (the GPU f32 kernel; `Hw` leaves opaque triangles
    /// to the device's test, `HwExact` resolves every primitive, triangles included, with
    /// vkray's own tests: the BVH's image bit for bit).
    pub enum Accel {
        Bvh = "bvh",
        None = "none",
        Hw = "hw",
        HwExact = "hw-exact",
    }
}

impl Accel {
    /// Whether it traces through ray queries.
    pub fn is_hardware(self) -> bool {
        matches!(self, Accel::Hw | Accel::HwExact)
    }
}

choice! {
    /// Whether the GPU pipeline is specialised to what the scene uses (the default) or keeps every
    /// shape, texture and shading path (kept for the bench; the images are the same).
    pub enum PipelineChoice {
        Specialised = "specialised",
        Generic = "generic",
    }
}

choice! {
    /// The ray-triangle test (docs/numerics.md).
    pub enum TriangleTest {
        Algebraic = "algebraic",
        Geometric = "geometric",
        Watertight = "watertight",
    }
}

choice! {
    /// Where a light's soft-shadow samples lie.
    pub enum ShadowPattern {
        Grid = "grid",
        Jittered = "jittered",
        SphereAngles = "sphereAngles",
        SphereSolidAngle = "sphereSolidAngle",
    }
}

choice! {
    /// How the CPU backend finds a ray's hits; the image is the same to the bit on each.
    pub enum CpuPath {
        /// The four-wide tree with the SIMD tests, eight paths of a tile at once (packets); each
        /// node and plane tested against all eight rays at once where the CPU has AVX2.
        Packet = "packet",
        /// Packets with each ray's node and plane tests in turn: what a CPU without AVX2 runs.
        PacketSse = "packet-sse",
        /// The four-wide tree, its node and triangle tests four lanes at once (SSE on x86-64),
        /// one ray at a time.
        Simd = "simd",
        /// The four-wide tree a lane at a time: what a machine without SSE or NEON runs.
        Plain = "plain",
        /// The kernel's binary tree, one primitive at a time.
        Binary = "binary",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_value_has_one_name_that_reads_back() {
        for (name, v) in Accel::NAMES {
            assert_eq!(v.name(), *name);
        }
        assert_eq!(Accel::ALL.len(), Accel::NAMES.len());
        assert_eq!(ShadowPattern::SphereSolidAngle.name(), "sphereSolidAngle");
        assert!(BackendChoice::Auto.help().starts_with("The GPU kernel"));
        assert_eq!(BackendChoice::Gpu.help(), "");
    }
}
