//! A rendered frame: what both backends return and every output and comparison reads.

/// Which per-pixel outputs a render keeps beside its 8-bit colour. The GPU kernel is specialised
/// to write only these (and the host reads back only these); the CPU backend keeps only these.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub struct Outputs {
    /// Linear RGBA as f32, before quantisation (tests, comparisons, the bench).
    pub linear: bool,
    /// The primary ray's object.
    pub object: bool,
    /// The primary ray's hit distance.
    pub depth: bool,
    /// The primary hit's normal, turned towards the ray.
    pub normal: bool,
}

impl Outputs {
    /// The 8-bit colour only: what a PNG needs.
    pub const IMAGE: Outputs = Outputs { linear: false, object: false, depth: false, normal: false };
    pub const ALL: Outputs = Outputs { linear: true, object: true, depth: true, normal: true };

    /// Both sets: what either asks for.
    pub fn with(self, other: Outputs) -> Outputs {
        Outputs {
            linear: self.linear || other.linear,
            object: self.object || other.object,
            depth: self.depth || other.depth,
            normal: self.normal || other.normal,
        }
    }
}

/// A pixel's outputs, each as the kernel writes it (f32 whatever the working precision), and its
/// 8-bit colour as the kernel packs it (`reference::output::pack_rgba8`).
#[derive(Debug, Clone, Copy)]
pub struct Pixel {
    pub color: [f32; 3],
    pub rgba8: [u8; 4],
    pub object: u32,
    pub depth: f32,
    pub normal: [f32; 3],
}

/// A rendered frame, row-major from the top. `rgba8` is always there; each other output is empty
/// unless asked for (`Outputs`).
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    pub width: u32,
    pub height: u32,
    /// The PNG's bytes: linear colour quantised by `reference::output::quantize` (no gamma), alpha 255.
    pub rgba8: Vec<u8>,
    /// Linear RGBA (alpha 1) per pixel.
    pub color: Vec<[f32; 4]>,
    /// The primary object per pixel (`layout::NO_OBJECT` where the primary ray hit nothing).
    pub object: Vec<u32>,
    /// The primary ray's hit distance per pixel (the kernel's INF where it hit nothing).
    pub depth: Vec<f32>,
    /// The primary hit's normal, turned towards the ray (zero where it hit nothing).
    pub normal: Vec<[f32; 3]>,
}

impl Frame {
    /// A frame of `width` x `height` zero pixels holding `outputs`.
    pub fn empty(width: u32, height: u32, outputs: Outputs) -> Frame {
        let n = width as usize * height as usize;
        let some = |on: bool| if on { n } else { 0 };
        Frame {
            width,
            height,
            rgba8: vec![0; n * 4],
            color: vec![[0.0; 4]; some(outputs.linear)],
            object: vec![0; some(outputs.object)],
            depth: vec![0.0; some(outputs.depth)],
            normal: vec![[0.0; 3]; some(outputs.normal)],
        }
    }

    /// Which outputs this frame holds.
    pub fn outputs(&self) -> Outputs {
        Outputs {
            linear: !self.color.is_empty(),
            object: !self.object.is_empty(),
            depth: !self.depth.is_empty(),
            normal: !self.normal.is_empty(),
        }
    }

    /// Pixel `i` becomes `p` in every output this frame holds.
    pub fn set(&mut self, i: usize, p: &Pixel) {
        let [r, g, b] = p.color;
        self.rgba8[4 * i..4 * i + 4].copy_from_slice(&p.rgba8);
        if let Some(c) = self.color.get_mut(i) {
            *c = [r, g, b, 1.0];
        }
        if let Some(o) = self.object.get_mut(i) {
            *o = p.object;
        }
        if let Some(d) = self.depth.get_mut(i) {
            *d = p.depth;
        }
        if let Some(n) = self.normal.get_mut(i) {
            *n = p.normal;
        }
    }

    /// Host bytes a width x height frame of `outputs` holds.
    pub fn bytes(width: u32, height: u32, outputs: Outputs) -> u64 {
        let per_pixel = 4 + [(outputs.linear, 16), (outputs.object, 4), (outputs.depth, 4), (outputs.normal, 12)]
            .iter()
            .map(|&(on, b)| if on { b } else { 0 })
            .sum::<u64>();
        width as u64 * height as u64 * per_pixel
    }

    /// An empty frame with room for `height` rows of `outputs`, so appending never reallocates
    /// (a growing 1 GiB vector would briefly be two).
    pub fn with_room(width: u32, height: u32, outputs: Outputs) -> Frame {
        let mut f = Frame::empty(width, 0, outputs);
        let n = width as usize * height as usize;
        let room = |on: bool| if on { n } else { 0 };
        f.rgba8.reserve_exact(n * 4);
        f.color.reserve_exact(room(outputs.linear));
        f.object.reserve_exact(room(outputs.object));
        f.depth.reserve_exact(room(outputs.depth));
        f.normal.reserve_exact(room(outputs.normal));
        f
    }

    /// Appends `rows` (of the same width and outputs) below this frame.
    pub fn append(&mut self, rows: Frame) {
        debug_assert!(rows.width == self.width);
        self.height += rows.height;
        self.rgba8.extend(rows.rgba8);
        self.color.extend(rows.color);
        self.object.extend(rows.object);
        self.depth.extend(rows.depth);
        self.normal.extend(rows.normal);
    }

    pub fn to_rgba8(&self) -> image::RgbaImage {
        image::RgbaImage::from_raw(self.width, self.height, self.rgba8.clone()).expect("frame size matches its pixels")
    }
}
