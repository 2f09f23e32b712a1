//! Compiles `glsl/*.comp` to SPIR-V (Vulkan 1.1 / SPIR-V 1.3) with the glslang crate, validates
//! it with naga, and checks the reflected bindings, push constants, specialisation constants and
//! std430 struct layouts against `src/layout.rs`, the structs the host uploads.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use glslang::{
    include::{IncludeHandler, IncludeResult, IncludeType},
    Compiler, CompilerOptions, ShaderInput, ShaderSource, ShaderStage, SpirvVersion, Target, VulkanVersion,
};
use naga::{AddressSpace, ArraySize, TypeInner};

#[allow(dead_code)]
mod layout {
    include!("src/material_params.rs");
    include!("src/shape_table.rs");
    include!("src/layout.rs");
}

/// One compiled kernel: the source, its output name, the preprocessor defines, and the layout
/// (bindings, workgroup size) that src/layout.rs promises for it.
struct Kernel {
    source: &'static str,
    output: &'static str,
    defines: &'static [(&'static str, Option<&'static str>)],
    float64: bool,
    /// Binding tables per descriptor set (index = set number), each set's tables concatenated.
    sets: &'static [&'static [&'static [(u32, layout::BindingKind)]]],
    /// The layout its structs have: the f64 kernel's records (true) or the f32 one's.
    f64_records: bool,
    workgroup: [u32; 3],
    /// A ray-query kernel (GL_EXT_ray_query): SPIR-V 1.4 for Vulkan 1.2, which naga cannot read.
    /// Its bindings are checked against its tables by their SPIR-V decorations instead
    /// (`check_decorations`); its structs are the same includes a naga-checked kernel reads.
    ray_query: bool,
}

const KERNELS: &[Kernel] = &[
    Kernel {
        source: "render.comp",
        output: "render.spv",
        defines: &[],
        float64: false,
        sets: &[&[layout::SCENE_BINDINGS], &[layout::RENDER_TARGET_BINDINGS]],
        f64_records: false,
        workgroup: [layout::WORKGROUP.0, layout::WORKGROUP.1, 1],
        ray_query: false,
    },
    Kernel {
        source: "render.comp",
        output: "render_f64.spv",
        defines: &[("VKRAY_F64", None)],
        float64: true,
        sets: &[&[layout::SCENE_BINDINGS_F64], &[layout::RENDER_TARGET_BINDINGS_F64]],
        f64_records: true,
        workgroup: [layout::WORKGROUP.0, layout::WORKGROUP.1, 1],
        ray_query: false,
    },
    Kernel {
        source: "ray_probe.comp",
        output: "ray_probe.spv",
        defines: &[],
        float64: false,
        sets: &[&[layout::SCENE_BINDINGS], &[layout::RAY_PROBE_BINDINGS]],
        f64_records: false,
        workgroup: [layout::PROBE_WORKGROUP, 1, 1],
        ray_query: false,
    },
    Kernel {
        source: "optics_probe.comp",
        output: "optics_probe.spv",
        defines: &[],
        float64: false,
        sets: &[&[layout::OPTICS_PROBE_BINDINGS]],
        f64_records: false,
        workgroup: [layout::PROBE_WORKGROUP, 1, 1],
        ray_query: false,
    },
    Kernel {
        source: "texture_probe.comp",
        output: "texture_probe.spv",
        defines: &[],
        float64: false,
        sets: &[&[layout::TEXTURE_PROBE_BINDINGS]],
        f64_records: false,
        workgroup: [layout::PROBE_WORKGROUP, 1, 1],
        ray_query: false,
    },
    Kernel {
        source: "ray_probe.comp",
        output: "ray_probe_rq.spv",
        defines: &[("VKRAY_RAY_QUERY", None)],
        float64: false,
        sets: &[&[layout::SCENE_BINDINGS], &[layout::RAY_PROBE_BINDINGS], &[layout::ACCEL_BINDINGS]],
        f64_records: false,
        workgroup: [layout::PROBE_WORKGROUP, 1, 1],
        ray_query: true,
    },
    Kernel {
        source: "render.comp",
        output: "render_rq.spv",
        defines: &[("VKRAY_RAY_QUERY", None)],
        float64: false,
        sets: &[&[layout::SCENE_BINDINGS], &[layout::RENDER_TARGET_BINDINGS], &[layout::ACCEL_BINDINGS]],
        f64_records: false,
        workgroup: [layout::WORKGROUP.0, layout::WORKGROUP.1, 1],
        ray_query: true,
    },
];

/// Serves `#include "x.glsl"` from `glsl/`, plus the generated `codes.glsl` and `records.glsl`.
struct Includer {
    dir: PathBuf,
}

impl IncludeHandler for Includer {
    fn include(&mut self, _: IncludeType, name: &str, _: &str, _: usize) -> Option<IncludeResult> {
        if name == "codes.glsl" {
            return Some(IncludeResult {
                name: "codes.glsl (generated from src/layout.rs)".into(),
                data: codes_glsl(),
            });
        }
        if name == "shape_buffers.glsl" || name == "shape_dispatch.glsl" {
            return Some(IncludeResult {
                name: format!("{name} (generated from the kind table, src/shape_table.rs)"),
                data: layout::shapes_glsl(name == "shape_dispatch.glsl"),
            });
        }
        if name == "records.glsl" {
            return Some(IncludeResult {
                name: "records.glsl (generated from the records of src/layout.rs)".into(),
                data: layout::records_glsl(),
            });
        }
        let path = self.dir.join(name);
        let data = std::fs::read_to_string(&path).ok()?;
        Some(IncludeResult { name: path.display().to_string(), data })
    }
}

fn codes_glsl() -> String {
    let mut s = String::from(
        "// Generated by build.rs from src/layout.rs: codes, binding numbers, spec ids, real constants.\n",
    );
    for (name, value) in layout::code::ALL {
        s += &format!("#define {name} {value}u\n");
    }
    for k in layout::ShapeKind::ALL {
        s += &format!("#define SHAPE_{} {}u\n", k.name().to_uppercase(), k.code());
    }
    s += &format!("#define SHAPE_KINDS {}u\n", layout::SHAPE_KINDS);
    // Layout qualifiers want plain integer literals.
    for (name, value) in layout::set::ALL {
        s += &format!("#define {name} {value}\n");
    }
    for (name, value) in layout::binding::ALL {
        s += &format!("#define BINDING_{name} {value}\n");
    }
    for k in layout::ShapeKind::ALL {
        s += &format!("#define BINDING_{} {}\n", k.list().to_uppercase(), k.binding());
    }
    for (name, value) in layout::target_binding::ALL {
        s += &format!("#define TARGET_BINDING_{name} {value}\n");
    }
    for (name, value) in layout::ray_binding::ALL {
        s += &format!("#define RAY_BINDING_{name} {value}\n");
    }
    for (name, value) in layout::accel_binding::ALL {
        s += &format!("#define ACCEL_BINDING_{name} {value}\n");
    }
    for (name, value) in layout::probe_binding::ALL {
        s += &format!("#define PROBE_BINDING_{name} {value}\n");
    }
    for (name, value) in layout::spec::ALL {
        s += &format!("#define SPEC_ID_{name} {value}\n");
    }
    for k in layout::ShapeKind::ALL {
        s += &format!("#define SPEC_ID_HAS_{} {}\n", k.list().to_uppercase(), k.has_spec_id());
    }
    // `{:e}` prints the shortest representation that reads back to the same f64.
    // UNIT_ROUNDOFF is the working precision's own: 2^-53 in the double build, 2^-24 in float.
    s += "#ifdef VKRAY_F64\n";
    for (name, value) in layout::REAL_CONSTANTS {
        s += &format!("#define {name} ({value:e}lf)\n");
    }
    s += &format!("#define UNIT_ROUNDOFF ({:e}lf)\n", f64::EPSILON / 2.0);
    s += "#else\n";
    for (name, value) in layout::REAL_CONSTANTS {
        s += &format!("#define {name} ({value:e})\n");
    }
    s += &format!("#define UNIT_ROUNDOFF ({:e})\n", f32::EPSILON as f64 / 2.0);
    s += "#endif\n";
    s
}

fn fail(msg: String) -> ! {
    eprintln!("error: {msg}");
    std::process::exit(1);
}

fn compile(dir: &Path, kernel: &Kernel) -> Vec<u32> {
    let path = dir.join(kernel.source);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| fail(format!("cannot read {}: {e}", path.display())));
    let compiler = Compiler::acquire().unwrap_or_else(|| fail("glslang unavailable".into()));
    let source = ShaderSource::from(text);
    let target = if kernel.ray_query {
        Target::Vulkan { version: VulkanVersion::Vulkan1_2, spirv_version: SpirvVersion::SPIRV1_4 }
    } else {
        Target::Vulkan { version: VulkanVersion::Vulkan1_1, spirv_version: SpirvVersion::SPIRV1_3 }
    };
    let options = CompilerOptions { target, ..Default::default() };
    let mut includer = Includer { dir: dir.to_path_buf() };
    let input = ShaderInput::new(&source, ShaderStage::Compute, &options, Some(kernel.defines), Some(&mut includer))
        .unwrap_or_else(|e| fail(format!("{}: {e}", path.display())));
    // glslang's log names the file (the included one where the error is) and the line.
    compiler
        .create_shader(input)
        .and_then(|shader| shader.compile())
        .unwrap_or_else(|e| fail(format!("GLSL compile of {} failed:\n{e}", path.display())))
}

fn validate(name: &str, words: &[u32], float64: bool) -> naga::Module {
    let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
    let module = naga::front::spv::parse_u8_slice(&bytes, &Default::default())
        .unwrap_or_else(|e| fail(format!("naga cannot parse {name}: {e:?}")));
    let mut caps = naga::valid::Capabilities::IMMEDIATES;
    if float64 {
        caps |= naga::valid::Capabilities::FLOAT64;
    }
    naga::valid::Validator::new(naga::valid::ValidationFlags::all(), caps)
        .validate(&module)
        .unwrap_or_else(|e| fail(format!("naga rejects {name}: {e:?}")));
    module
}

fn type_name(module: &naga::Module, ty: naga::Handle<naga::Type>) -> String {
    let t = &module.types[ty];
    match (&t.name, &t.inner) {
        (Some(n), _) => n.clone(),
        (None, TypeInner::Vector { size, scalar }) if scalar.kind == naga::ScalarKind::Float => {
            format!("vec{}", *size as u8)
        }
        (None, TypeInner::Scalar(s)) if s.kind == naga::ScalarKind::Uint => "uint".into(),
        (None, TypeInner::Scalar(s)) if s.kind == naga::ScalarKind::Float && s.width == 4 => "float".into(),
        (None, TypeInner::Scalar(s)) if s.kind == naga::ScalarKind::Float && s.width == 8 => "double".into(),
        (None, inner) => format!("{inner:?}"),
    }
}

/// The reflected struct must equal the Rust one: same size, and every GLSL member at the offset
/// of the Rust field of the same name; Rust-only fields must be explicit `_pad` fields.
fn check_struct(k: &Kernel, module: &naga::Module, ty: naga::Handle<naga::Type>) {
    let kernel = k.output;
    let name = type_name(module, ty);
    let TypeInner::Struct { members, span } = &module.types[ty].inner else {
        return;
    };
    let layouts = layout::struct_layouts(k.f64_records);
    let rust = layouts
        .iter()
        .find(|l| l.glsl == name)
        .unwrap_or_else(|| fail(format!("{kernel}: GLSL struct {name} has no Rust twin in src/layout.rs")));
    if *span as usize != rust.size {
        fail(format!("{kernel}: struct {name} is {span} bytes in std430 but {} is {} bytes", rust.rust, rust.size));
    }
    let mut rust_fields: HashMap<&str, usize> = rust.members.iter().copied().collect();
    for m in members {
        let mname = m.name.clone().unwrap_or_default();
        match rust_fields.remove(mname.as_str()) {
            Some(off) if off == m.offset as usize => {}
            Some(off) => {
                fail(format!("{kernel}: {name}.{mname} is at offset {} in GLSL but {off} in {}", m.offset, rust.rust))
            }
            None => fail(format!("{kernel}: {name}.{mname} is missing from {}", rust.rust)),
        }
    }
    if let Some((f, _)) = rust_fields.iter().find(|(f, _)| !f.starts_with("_pad")) {
        fail(format!("{kernel}: {}.{f} does not exist in GLSL struct {name}", rust.rust));
    }
}

fn check_reflection(k: &Kernel, module: &naga::Module) {
    let kernel = k.output;
    let ep = module.entry_points.first().unwrap_or_else(|| fail(format!("{kernel}: no entry point")));
    if ep.workgroup_size != k.workgroup {
        fail(format!("{kernel}: workgroup size {:?} but src/layout.rs says {:?}", ep.workgroup_size, k.workgroup));
    }
    let mut seen = vec![];
    let mut push_seen = false;
    for (_, var) in module.global_variables.iter() {
        if var.space == AddressSpace::Immediate {
            check_struct(k, module, var.ty);
            push_seen = true;
            continue;
        }
        let Some(binding) = &var.binding else {
            continue;
        };
        let set = binding.group;
        let tables = k.sets.get(set as usize).unwrap_or_else(|| {
            fail(format!("{kernel}: binding {} is in set {set}, which src/layout.rs does not give it", binding.binding))
        });
        let expected =
            tables.iter().flat_map(|t| t.iter()).find(|(b, _)| *b == binding.binding).map(|(_, k)| k).unwrap_or_else(
                || {
                    fail(format!(
                        "{kernel}: binding {} of set {set} is not in that set's table in src/layout.rs",
                        binding.binding
                    ))
                },
            );
        let TypeInner::Struct { members, .. } = &module.types[var.ty].inner else {
            fail(format!("{kernel}: binding {} is not a buffer block", binding.binding));
        };
        let inner = members[0].ty;
        match (&module.types[inner].inner, expected) {
            (TypeInner::Array { base, size: ArraySize::Dynamic, stride }, layout::BindingKind::Array(elem, size)) => {
                let got = type_name(module, *base);
                if got != *elem || *stride as usize != *size {
                    fail(format!(
                        "{kernel}: binding {} holds {got}[] with stride {stride}, Rust expects {elem}[] with stride {size}",
                        binding.binding
                    ));
                }
                check_struct(k, module, *base);
            }
            (TypeInner::Struct { .. }, layout::BindingKind::Single(elem)) => {
                let got = type_name(module, inner);
                if got != *elem {
                    fail(format!("{kernel}: binding {} holds {got}, Rust expects {elem}", binding.binding));
                }
                check_struct(k, module, inner);
            }
            (other, _) => {
                fail(format!("{kernel}: binding {} holds {other:?}, Rust expects {expected:?}", binding.binding))
            }
        }
        seen.push((set, binding.binding));
    }
    if !push_seen {
        fail(format!("{kernel}: no push-constant block"));
    }
    for (set, tables) in k.sets.iter().enumerate() {
        for (b, _) in tables.iter().flat_map(|t| t.iter()) {
            if !seen.contains(&(set as u32, *b)) {
                fail(format!("{kernel}: binding {b} of set {set} in src/layout.rs is not declared by the kernel"));
            }
        }
    }
    for (_, o) in module.overrides.iter() {
        let id = o.id.map(u32::from);
        let name = o.name.clone().unwrap_or_default();
        let has_kind = layout::ShapeKind::ALL
            .iter()
            .any(|k| Some(k.has_spec_id()) == id && name == format!("HAS_{}", k.list().to_uppercase()));
        if !has_kind && !layout::spec::ALL.iter().any(|(n, i)| Some(*i) == id && *n == name) {
            fail(format!("{kernel}: specialisation constant {name} (id {id:?}) is not in src/layout.rs spec"));
        }
    }
}

/// A ray-query kernel's (set, binding) pairs, read from its SPIR-V's OpDecorate instructions,
/// against its tables in src/layout.rs: every binding the kernel declares is in its set's table
/// and every table entry is declared.
fn check_decorations(k: &Kernel, words: &[u32]) {
    const OP_DECORATE: u32 = 71;
    const BINDING: u32 = 33;
    const DESCRIPTOR_SET: u32 = 34;
    let mut by_id: std::collections::BTreeMap<u32, (Option<u32>, Option<u32>)> = Default::default();
    let mut at = 5; // after the header
    while at < words.len() {
        let (count, op) = ((words[at] >> 16) as usize, words[at] & 0xffff);
        if count == 0 {
            fail(format!("{}: malformed SPIR-V at word {at}", k.output));
        }
        if op == OP_DECORATE && count >= 4 {
            let entry = by_id.entry(words[at + 1]).or_default();
            match words[at + 2] {
                BINDING => entry.1 = Some(words[at + 3]),
                DESCRIPTOR_SET => entry.0 = Some(words[at + 3]),
                _ => {}
            }
        }
        at += count;
    }
    let mut declared: Vec<(u32, u32)> = by_id.values().filter_map(|(s, b)| Some((s.unwrap_or(0), (*b)?))).collect();
    declared.sort_unstable();
    let mut promised: Vec<(u32, u32)> = k
        .sets
        .iter()
        .enumerate()
        .flat_map(|(set, tables)| tables.iter().flat_map(|t| t.iter()).map(move |(b, _)| (set as u32, *b)))
        .collect();
    promised.sort_unstable();
    if declared != promised {
        fail(format!("{}: declares (set, binding) {declared:?} but src/layout.rs gives {promised:?}", k.output));
    }
}

fn main() {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap());
    let glsl = manifest.join("glsl");
    let out = PathBuf::from(std::env::var("OUT_DIR").unwrap());
    println!("cargo:rerun-if-changed=src/layout.rs");
    println!("cargo:rerun-if-changed=src/material_params.rs");
    println!("cargo:rerun-if-changed=src/shape_table.rs");
    println!("cargo:rerun-if-changed=glsl");
    for entry in std::fs::read_dir(&glsl).expect("glsl/ exists") {
        println!("cargo:rerun-if-changed={}", entry.unwrap().path().display());
    }
    for kernel in KERNELS {
        let words = compile(&glsl, kernel);
        if kernel.ray_query {
            check_decorations(kernel, &words);
        } else {
            let module = validate(kernel.output, &words, kernel.float64);
            check_reflection(kernel, &module);
        }
        let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_le_bytes()).collect();
        std::fs::write(out.join(kernel.output), bytes).expect("write SPIR-V");
    }
}
