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
        self.rows_mut().set(i, p);
    }

    /// Every output's pixels, writable in place.
    fn rows_mut(&mut self) -> RowsMut<'_> {
        RowsMut {
            rgba8: &mut self.rgba8,
            color: &mut self.color,
            object: &mut self.object,
            depth: &mut self.depth,
            normal: &mut self.normal,
        }
    }

    /// `rows` more rows of zero pixels of `outputs` at the bottom (in place: within `with_room`'s
    /// room, no reallocation), handed back cut into strips of `strip` rows, top first, each
    /// writable on its own: the CPU backend renders its strips straight into the frame.
    pub fn grow_strips(&mut self, rows: u32, strip: u32, outputs: Outputs) -> Vec<RowsMut<'_>> {
        let start = self.width as usize * self.height as usize;
        let n = start + self.width as usize * rows as usize;
        let some = |on: bool| if on { n } else { 0 };
        self.rgba8.resize(n * 4, 0);
        self.color.resize(some(outputs.linear), [0.0; 4]);
        self.object.resize(some(outputs.object), 0);
        self.depth.resize(some(outputs.depth), 0.0);
        self.normal.resize(some(outputs.normal), [0.0; 3]);
        self.height += rows;
        let per_strip = self.width as usize * strip.max(1) as usize;
        let mut rest = self.rows_mut().split_at(start).1;
        let mut strips = vec![];
        while !rest.rgba8.is_empty() {
            let (head, tail) = rest.split_at(per_strip);
            strips.push(head);
            rest = tail;
        }
        strips
    }

    /// Host bytes a width x height frame of `outputs` holds.
    pub fn bytes(width: u32, height: u32, outputs: Outputs) -> u64 {
        let per_pixel = 4 + [(outputs.linear, 16), (outputs.object, 4), (outputs.depth, 4), (outputs.normal, 12)]
            .iter()
            .map(|&(on, b)| if on { b } else { 0 })
            .sum::<u64>();
        width as u64 * height as u64 * per_pixel
    }

    /// An empty frame with room for `height` rows of `outputs`, so growing it never reallocates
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

    pub fn to_rgba8(&self) -> image::RgbaImage {
        image::RgbaImage::from_raw(self.width, self.height, self.rgba8.clone()).expect("frame size matches its pixels")
    }
}

/// Consecutive pixels of a frame, each output's own slice of them (empty for an output the frame
/// does not hold), written in place: `Frame::grow_strips`.
pub struct RowsMut<'a> {
    rgba8: &'a mut [u8],
    color: &'a mut [[f32; 4]],
    object: &'a mut [u32],
    depth: &'a mut [f32],
    normal: &'a mut [[f32; 3]],
}

impl<'a> RowsMut<'a> {
    /// Pixel `i` of these becomes `p` in every output they hold.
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

    /// The first `n` pixels (at most all) and the rest.
    fn split_at(self, n: usize) -> (Self, Self) {
        fn cut<T>(s: &mut [T], at: usize) -> (&mut [T], &mut [T]) {
            s.split_at_mut(at.min(s.len()))
        }
        let (rgba8, rgba8_rest) = cut(self.rgba8, 4 * n);
        let (color, color_rest) = cut(self.color, n);
        let (object, object_rest) = cut(self.object, n);
        let (depth, depth_rest) = cut(self.depth, n);
        let (normal, normal_rest) = cut(self.normal, n);
        (
            RowsMut { rgba8, color, object, depth, normal },
            RowsMut {
                rgba8: rgba8_rest,
                color: color_rest,
                object: object_rest,
                depth: depth_rest,
                normal: normal_rest,
            },
        )
    }
}
