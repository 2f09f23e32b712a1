// Every material parameter, declared once (issue 34). This file is `include!`d by build.rs
// beside src/layout.rs and is the crate's first module (`#[macro_use]`), so each site below sees
// the table. A line gives the field, its GLSL type in the kernel's `Material` (real and vec3r
// follow the kernel's precision; `uint` names the model's type: a count or a coded enum), its key
// in a scene file's material, the reader method that checks the value, and the default
// (scene-format.md §1). The sites that read the table:
// - src/layout.rs: the uploaded record `GpuMaterial` and, through build.rs, the GLSL struct;
// - src/scene/material.rs: the scene model's `Material`, its defaults, its keys and its reader;
// - src/flat/scene_data.rs: the flat `Material<R>` in the working precision, made from the model;
// - src/gpu/pack.rs: the record made from the flat material.
// A new parameter is a line here, its use in the GLSL and its use in the reference. The order is
// the record's: a scalar after each vector fills the vector's std430 slot.
macro_rules! material_params {
    ($then:ident) => {
        $then! {
            color: vec3r = "color" colour or DVec3::splat(0.5);
            /// The light model.
            kind: uint MaterialKind = "type" choice(MaterialKind::NAMES) or MaterialKind::Lambert;
            /// Phong's specular colour and exponent (float in both kernels: GLSL's pow has no
            /// double overload).
            specular: vec3r = "specular" colour or DVec3::ZERO;
            shininess: float = "shininess" non_negative or 10000.0;
            reflect_type: uint ReflectType = "reflectType" choice(ReflectType::NAMES) or ReflectType::None;
            reflectivity: real = "reflectivity" non_negative or 0.0;
            refraction_ratio: real = "refractionRatio" positive or 0.8;
            /// A texture over the colour.
            special: uint Special = "special" choice(Special::NAMES) or Special::None;
            /// Checker tile size; a material without one takes the scene's `vkray.checkerSize`.
            checker_size: real = "checkerSize" positive or DEFAULT_CHECKER_SIZE;
            /// Perlin texture: frequency (noise cells per unit) and fractal octaves.
            noise_frequency: real = "frequency" positive or 0.2;
            noise_octaves: uint u32 = "octaves" integer(1, 16) or 4;
        }
    };
}
