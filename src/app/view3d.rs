//! The 3-D view: mouse orbit, pan and zoom, picking via-points (click, shift-click,
//! ctrl-drag box), the paint callback, the colour legend.

use std::sync::Arc;

use egui::{Align2, Color32, FontId, Pos2, Rect, Sense, Stroke, StrokeKind, Vec2};

use super::scene::{AXIS_COLOURS, speed_colour};
use super::selection::Pick;
use crate::render::{OrbitCamera, Segment, SolidsFrame, ViewCallback};

/// What the view draws this frame.
pub struct ViewInput<'a> {
    pub segments: &'a Arc<Vec<Segment>>,
    pub generation: u64,
    pub gpu: bool,
    /// The arm and the part's surface, drawn under the lines.
    pub solids: Option<SolidsFrame>,
    /// Title and range of the colour legend.
    pub legend: Option<(&'a str, f64, f64)>,
    /// The pose hovered in a plot (position mm, unit quaternion), marked over the view.
    pub marker: Option<([f64; 3], [f64; 4])>,
    /// The picked via-points' positions, mm, ringed over the view.
    pub selected: &'a [[f64; 3]],
}

/// What the view reports: where it is on screen, and what the pointer picked.
pub struct ViewOutput {
    pub rect: Rect,
    pub pick: Option<Pick>,
}

/// Colour of the picked via-points' rings and of the pick box.
pub const PICK_COLOUR: Color32 = Color32::from_rgb(0, 230, 255);

/// Length of the hover marker's tool axes, mm.
const MARKER_AXIS_MM: f64 = 80.0;

/// Draws the view into the remaining space; `box_from` is where a ctrl-drag began.
pub fn view_ui(
    ui: &mut egui::Ui,
    camera: &mut OrbitCamera,
    box_from: &mut Option<Pos2>,
    input: &ViewInput<'_>,
) -> ViewOutput {
    let size = ui.available_size().max(Vec2::splat(50.0));
    let (rect, response) = ui.allocate_exact_size(size, Sense::click_and_drag());
    let pointer = response
        .interact_pointer_pos()
        .or_else(|| ui.input(|i| i.pointer.latest_pos()));
    let pick = pointer_ui(ui, &response, camera, box_from, pointer);
    let painter = ui.painter_at(rect);
    // No background fill: the frame's clear colour shows through (see `panel_frame`).
    if input.gpu {
        let ppp = ui.ctx().pixels_per_point();
        let cb = ViewCallback {
            segments: input.segments.clone(),
            solids: input.solids.clone(),
            generation: input.generation,
            clip_from_world: camera.clip_from_world(rect.width() / rect.height().max(1.0)),
            viewport_px: [rect.width() * ppp, rect.height() * ppp],
        };
        painter.add(egui_wgpu::Callback::new_paint_callback(rect, cb));
    } else {
        painter.text(
            rect.center(),
            Align2::CENTER_CENTER,
            "The 3-D view needs the wgpu renderer.",
            FontId::proportional(16.0),
            Color32::GRAY,
        );
    }
    if let Some((p, q)) = input.marker {
        marker(&painter, camera, rect, p, q);
    }
    picks(
        &painter,
        camera,
        rect,
        input.selected,
        box_from.zip(pointer),
    );
    if let Some((title, v0, v1)) = input.legend {
        legend(&painter, rect, title, v0, v1);
    }
    painter.text(
        rect.left_bottom() + Vec2::new(8.0, -8.0),
        Align2::LEFT_BOTTOM,
        "drag: orbit   shift/right drag: pan   scroll: zoom   click: pick   shift-click: add   \
         ctrl-drag: box   space: play",
        FontId::proportional(12.0),
        Color32::from_gray(170),
    );
    ViewOutput { rect, pick }
}

/// The pointer over the view: a click or a ctrl-drag box picks, a drag orbits (shift or
/// the right button: pans), the wheel zooms.
fn pointer_ui(
    ui: &egui::Ui,
    response: &egui::Response,
    camera: &mut OrbitCamera,
    box_from: &mut Option<Pos2>,
    pointer: Option<Pos2>,
) -> Option<Pick> {
    let modifiers = ui.input(|i| i.modifiers);
    let mut pick = None;
    if response.drag_started_by(egui::PointerButton::Primary) && modifiers.command {
        *box_from = ui.input(|i| i.pointer.press_origin());
    }
    if response.clicked() {
        pick = pointer.map(|at| Pick::Click {
            at,
            add: modifiers.shift,
        });
    }
    if box_from.is_some() {
        if response.drag_stopped() || !response.dragged() {
            pick = box_from.take().zip(pointer).map(|(a, b)| Pick::Box {
                rect: Rect::from_two_pos(a, b),
                add: modifiers.shift,
            });
        }
    } else if response.dragged_by(egui::PointerButton::Secondary)
        || response.dragged_by(egui::PointerButton::Middle)
        || (response.dragged_by(egui::PointerButton::Primary) && modifiers.shift)
    {
        let d = response.drag_delta();
        camera.pan(d.x, d.y, response.rect.height());
    } else if response.dragged_by(egui::PointerButton::Primary) {
        let d = response.drag_delta();
        camera.orbit(d.x, d.y);
    }
    if response.hovered() {
        let scroll = ui.input(|i| i.smooth_scroll_delta.y);
        if scroll != 0.0 {
            camera.zoom(scroll);
        }
    }
    pick
}

/// Rings round the picked via-points, and the box being dragged (its two corners).
fn picks(
    painter: &egui::Painter,
    camera: &OrbitCamera,
    rect: Rect,
    selected: &[[f64; 3]],
    dragging: Option<(Pos2, Pos2)>,
) {
    for p in selected {
        if let Some(s) = project(camera, rect, *p) {
            painter.circle_stroke(s, 6.0, Stroke::new(2.0, PICK_COLOUR));
        }
    }
    if let Some((a, b)) = dragging {
        let r = Rect::from_two_pos(a, b);
        painter.rect_filled(r, 0.0, PICK_COLOUR.gamma_multiply(0.12));
        painter.rect_stroke(r, 0.0, Stroke::new(1.0, PICK_COLOUR), StrokeKind::Inside);
    }
}

/// Where `p` (mm) lies on screen, if in front of the camera.
pub fn project(camera: &OrbitCamera, rect: Rect, p: [f64; 3]) -> Option<Pos2> {
    camera
        .project(
            [p[0] as f32, p[1] as f32, p[2] as f32],
            [rect.left(), rect.top()],
            [rect.width(), rect.height()],
        )
        .map(|s| Pos2::new(s[0], s[1]))
}

/// The hovered pose, painted by egui over the 3-D view: it follows the pointer every frame
/// without rebuilding or re-uploading the scene.
fn marker(painter: &egui::Painter, camera: &OrbitCamera, rect: Rect, p: [f64; 3], q: [f64; 4]) {
    let project = |v: [f64; 3]| project(camera, rect, v);
    let Some(centre) = project(p) else {
        return;
    };
    let r = crate::frames::euler::matrix_from_quat(q);
    for (axis, colour) in AXIS_COLOURS.iter().enumerate() {
        let tip = [0, 1, 2].map(|c| p[c] + r[c][axis] * MARKER_AXIS_MM);
        if let Some(t) = project(tip) {
            painter.line_segment([centre, t], Stroke::new(3.0, *colour));
        }
    }
    painter.circle_filled(centre, 6.0, Color32::from_rgb(255, 255, 0));
}

fn legend(painter: &egui::Painter, rect: Rect, title: &str, v0: f64, v1: f64) {
    let decimals = if v1 >= 10.0 { 0 } else { 3 };
    let bar = Rect::from_min_size(
        rect.right_top() + Vec2::new(-46.0, 30.0),
        Vec2::new(14.0, 150.0),
    );
    let mut mesh = egui::Mesh::default();
    let steps = 24;
    for i in 0..=steps {
        let t = i as f32 / steps as f32;
        let y = bar.bottom() - t * bar.height();
        let c = speed_colour(t as f64);
        mesh.colored_vertex(Pos2::new(bar.left(), y), c);
        mesh.colored_vertex(Pos2::new(bar.right(), y), c);
        if i > 0 {
            let b = 2 * i as u32;
            mesh.add_triangle(b - 2, b - 1, b);
            mesh.add_triangle(b - 1, b, b + 1);
        }
    }
    painter.add(egui::Shape::mesh(mesh));
    painter.rect_stroke(
        bar,
        0.0,
        Stroke::new(1.0, Color32::from_gray(140)),
        StrokeKind::Outside,
    );
    let font = FontId::proportional(12.0);
    let text = Color32::from_gray(220);
    painter.text(
        bar.left_top() + Vec2::new(-4.0, -6.0),
        Align2::RIGHT_BOTTOM,
        title,
        font.clone(),
        text,
    );
    painter.text(
        bar.left_top() + Vec2::new(-4.0, 0.0),
        Align2::RIGHT_CENTER,
        format!("{v1:.decimals$}"),
        font.clone(),
        text,
    );
    painter.text(
        bar.left_center() + Vec2::new(-4.0, 0.0),
        Align2::RIGHT_CENTER,
        format!("{:.decimals$}", 0.5 * (v0 + v1)),
        font.clone(),
        text,
    );
    painter.text(
        bar.left_bottom() + Vec2::new(-4.0, 0.0),
        Align2::RIGHT_CENTER,
        format!("{v0:.decimals$}"),
        font.clone(),
        text,
    );
    let key = [
        (Color32::from_rgb(255, 140, 0), "re-orientation zone"),
        (super::scene::VIOLATION_COLOUR, "out of tolerance"),
        (Color32::from_rgb(190, 120, 255), "curvature"),
        (Color32::from_rgb(200, 200, 200), "pinned baseline"),
    ];
    for (i, (c, label)) in key.iter().enumerate() {
        let y = bar.bottom() + 22.0 + i as f32 * 16.0;
        let p = Pos2::new(bar.right(), y);
        painter.circle_filled(p, 4.0, *c);
        painter.text(
            p + Vec2::new(-10.0, 0.0),
            Align2::RIGHT_CENTER,
            *label,
            font.clone(),
            text,
        );
    }
}
