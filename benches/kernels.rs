//! `cargo bench`: the BVH build, the CPU intersectors, and one frame per backend (criterion).
//! Speed across settings and against error is `vkray bench`; this tracks the building blocks.

use criterion::measurement::WallTime;
use criterion::{black_box, criterion_group, criterion_main, BenchmarkGroup, Criterion};
use glam::Vec3A as Vec3;
use std::path::Path;
use vkray::frame::Outputs;
use vkray::gpu::ContextOptions;
use vkray::reference::shapes::{self, Ray};
use vkray::render::backend::{BackendChoice, Precision, RenderOptions, Source};
use vkray::scene::{load_scene, PipelineChoice};

fn scene(path: &str, w: u32, h: u32) -> vkray::scene::Scene {
    let mut s = load_scene(Path::new(path)).expect("a shipped scene");
    s.settings.width = w;
    s.settings.height = h;
    s
}

/// f32 on `backend` with `threads`, keeping `outputs`.
fn options(backend: BackendChoice, threads: Option<usize>, outputs: Outputs) -> RenderOptions {
    RenderOptions {
        backend,
        precision: Precision::F32,
        frame: 0,
        threads,
        cpu_path: vkray::choices::CpuPath::Packet,
        gpu: ContextOptions::default(),
        outputs,
    }
}

/// Frame 0 of `s` through a running `Source` as benchmark `name` (skipped, with why, where the
/// backend is missing).
fn bench_frames(group: &mut BenchmarkGroup<WallTime>, name: &str, s: &vkray::scene::Scene, o: &RenderOptions) {
    match Source::new(s, o) {
        Ok(mut source) => {
            group.bench_function(name, |b| b.iter(|| black_box(source.render(0).expect("a frame"))));
        }
        Err(e) => eprintln!("{name}: skipped ({e})"),
    }
}

fn bvh_build(c: &mut Criterion) {
    let bunny = scene("scenes/bunny.json", 4, 4);
    let data = vkray::flat::SceneData::<f32>::new(&bunny, 4, 4);
    c.bench_function("bvh build, 27,864-triangle bunny", |b| b.iter(|| black_box(vkray::flat::bvh::build(&data))));
}

fn intersectors(c: &mut Criterion) {
    // A fan of rays from one origin over a unit-sized target: about half hit.
    let rays: Vec<Ray<f32>> = (0..256)
        .map(|i| {
            let (u, v) = ((i % 16) as f32 / 8.0 - 1.0, (i / 16) as f32 / 8.0 - 1.0);
            Ray { origin: Vec3::new(0.0, 0.0, -5.0), dir: Vec3::new(u * 0.3, v * 0.3, 1.0).normalize() }
        })
        .collect();
    let t_min = 1e-4;
    let mut group = c.benchmark_group("intersect 256 rays (f32 reference)");
    group.bench_function("sphere", |b| {
        b.iter(|| rays.iter().filter(|r| shapes::intersect_sphere_stable(r, Vec3::ZERO, 1.0, t_min).is_some()).count())
    });
    let (a, b2, c2) = (Vec3::new(-1.0, -1.0, 0.0), Vec3::new(1.0, -1.0, 0.0), Vec3::new(0.0, 1.0, 0.0));
    group.bench_function("triangle, watertight", |b| {
        b.iter(|| rays.iter().filter(|r| shapes::intersect_triangle_watertight(r, a, b2, c2, t_min).is_some()).count())
    });
    group.bench_function("cuboid", |b| {
        b.iter(|| {
            rays.iter()
                .filter(|r| shapes::intersect_cuboid(r, Vec3::splat(-0.7), Vec3::splat(0.7), t_min).is_some())
                .count()
        })
    });
    let (bottom, top) = (Vec3::new(0.0, -1.0, 0.0), Vec3::new(0.0, 1.0, 0.3));
    group.bench_function("cylinder", |b| {
        b.iter(|| rays.iter().filter(|r| shapes::intersect_cylinder(r, bottom, top, 0.6, t_min).is_some()).count())
    });
    group.bench_function("cone", |b| {
        b.iter(|| rays.iter().filter(|r| shapes::intersect_cone(r, bottom, top, 0.8, t_min).is_some()).count())
    });
    group.finish();
}

fn frames(c: &mut Criterion) {
    let s = scene("scenes/default.json", 160, 120);
    let mut group = c.benchmark_group("one 160x120 frame of scenes/default.json");
    group.sample_size(20);
    for (name, o) in [
        ("cpu, 1 thread", options(BackendChoice::Cpu, Some(1), Outputs::IMAGE)),
        ("cpu, all threads", options(BackendChoice::Cpu, None, Outputs::IMAGE)),
        ("gpu", options(BackendChoice::Gpu, None, Outputs::IMAGE)),
    ] {
        bench_frames(&mut group, name, &s, &o);
    }
    group.finish();
}

/// The CPU backend's frame on each of its paths (`CpuPath`): the binary tree (the kernel's, which
/// the reference render walks), the four-wide tree a lane at a time, and with four-lane node and
/// triangle tests; one thread, so the figure is CPU time. The images are the same
/// (tests/cpu_traversal.rs).
fn cpu_trees(c: &mut Criterion) {
    let mut group = c.benchmark_group("one 640x360 CPU frame (1 thread), by CPU path");
    group.sample_size(10);
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().expect("a pool");
    for path in ["scenes/bunny.json", "scenes/bounce.json"] {
        let s = scene(path, 640, 360);
        let data = vkray::render::backend::scene_data::<f32>(&s, 0);
        for cpu_path in vkray::choices::CpuPath::ALL {
            let data = data.clone().with_cpu_tree(*cpu_path);
            group.bench_function(format!("{path}/{}", cpu_path.name()), |b| {
                b.iter(|| pool.install(|| black_box(vkray::reference::render_outputs(&data, Outputs::IMAGE))))
            });
        }
    }
    group.finish();
}

/// What the kernel writes and the host reads back (issue 10 item 4): the 8-bit image alone (4 B a
/// pixel), the path before it (linear f32 colour and the object id, 20 B), and every output (44 B).
fn outputs(c: &mut Criterion) {
    let s = scene("scenes/default.json", 1280, 720);
    let mut group = c.benchmark_group("one 1280x720 frame of scenes/default.json on the GPU, by outputs");
    group.sample_size(10);
    let old = Outputs { linear: true, object: true, ..Outputs::IMAGE };
    for (name, outputs) in [("image only", Outputs::IMAGE), ("linear + object", old), ("all outputs", Outputs::ALL)] {
        bench_frames(&mut group, name, &s, &options(BackendChoice::Gpu, None, outputs));
    }
    group.finish();
}

/// The pipeline specialised to each shipped scene against the generic one (issue 10's target: the
/// specialised one at least as fast on every scene). Steady-state frames; the images are the same
/// (tests/parity.rs).
fn specialisation(c: &mut Criterion) {
    let mut group = c.benchmark_group("one 320x240 GPU frame, specialised vs generic pipeline");
    group.sample_size(10).warm_up_time(std::time::Duration::from_secs(1));
    group.measurement_time(std::time::Duration::from_secs(
        std::env::var("VKRAY_BENCH_SECONDS").ok().and_then(|s| s.parse().ok()).unwrap_or(3),
    ));
    let mut paths: Vec<_> =
        std::fs::read_dir("scenes").expect("scenes/").filter_map(|e| e.ok()).map(|e| e.path()).collect();
    paths.retain(|p| p.extension().is_some_and(|x| x == "json"));
    paths.sort();
    for path in paths {
        let mut s = scene(path.to_str().expect("a UTF-8 path"), 320, 240);
        let name = path.file_stem().expect("a file").to_string_lossy().to_string();
        for (label, choice) in [("specialised", PipelineChoice::Specialised), ("generic", PipelineChoice::Generic)] {
            s.settings.pipeline = choice;
            bench_frames(
                &mut group,
                &format!("{name}/{label}"),
                &s,
                &options(BackendChoice::Gpu, None, Outputs::IMAGE),
            );
        }
    }
    group.finish();
}

/// Start-up on the GPU, which bounds a one-frame render on lavapipe: a fresh device context alone,
/// and with the render pipeline of a scene (its upload too, which is small here), specialised and
/// generic. Mesa's shader cache is warm after the first iteration, as it is for a user's second
/// render; what remains is the driver's SPIR-V → NIR front end and its passes.
fn start_up(c: &mut Criterion) {
    use vkray::gpu::{Context, Renderer};
    use vkray::render::backend::scene_data;
    let mut group = c.benchmark_group("GPU start-up");
    group.sample_size(10);
    if let Err(e) = Context::new(&ContextOptions::default()) {
        eprintln!("GPU start-up: skipped ({e})");
        return;
    }
    group.bench_function("device context", |b| {
        b.iter(|| black_box(Context::new(&ContextOptions::default()).expect("a device")))
    });
    for path in ["scenes/default.json", "scenes/bunny.json"] {
        let mut s = scene(path, 320, 240);
        for (label, choice) in [("specialised", PipelineChoice::Specialised), ("generic", PipelineChoice::Generic)] {
            s.settings.pipeline = choice;
            let data = scene_data::<f32>(&s, 0);
            group.bench_function(format!("context + {label} pipeline of {path}"), |b| {
                b.iter(|| {
                    let ctx = Context::new(&ContextOptions::default()).expect("a device");
                    black_box(Renderer::with_outputs(&ctx, &data, Outputs::IMAGE).expect("a renderer"));
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bvh_build, intersectors, cpu_trees, frames, outputs, specialisation, start_up);
criterion_main!(benches);
