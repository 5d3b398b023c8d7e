//! The figures of a run's free surfaces (`wetbed post --reference none`,
//! `--animation`): eta(t) at gauge positions, and the free surface of every
//! dump as an animated GIF, with the reference profiles on the frames
//! nearest their times when the post has a reference. The numbers come
//! from `wetbed_postproc` ([`RunSurfaces`], [`Gauges`]); this module only
//! draws them.

use std::path::Path;

use plotters::prelude::RGBColor;
use wetbed_postproc::{Gauges, RunSurfaces};

use crate::ReportError;
use crate::plot::{Figure, Layer, Panel, SeriesLabelPosition, XyPanel, series_color};

/// The animation's file name, beside the post's files.
pub const ANIMATION_FILE: &str = "surface.gif";

/// The gauge figure's file stem (`gauges.png`, `gauges.svg`).
pub const GAUGES_STEM: &str = "gauges";

/// How long each frame of the animation shows, ms.
const FRAME_MS: u32 = 250;

/// Pixel size of the animation (a 2 m x 0.2 m tank, stretched upwards).
const FRAME_SIZE: (u32, u32) = (1100, 340);

/// eta(t) at every gauge of `gauges`, one curve per gauge (gaps where the
/// gauge is dry), for the run named `run`.
pub fn gauge_figure(gauges: &Gauges, run: &str) -> Figure {
    let layers = gauges
        .x
        .iter()
        .enumerate()
        .flat_map(|(k, x)| {
            let points: Vec<(f64, f64)> = gauges
                .t
                .iter()
                .zip(&gauges.eta)
                .map(|(&t, row)| (t, row[k].unwrap_or(f64::NAN)))
                .collect();
            let color = series_color(k);
            [
                Layer::Lines {
                    label: format!("x = {x} m"),
                    lines: vec![points.clone()],
                    color,
                    width: 2,
                },
                Layer::Markers {
                    label: String::new(),
                    points,
                    color,
                    radius: 3,
                },
            ]
        })
        .collect();
    Figure {
        stem: GAUGES_STEM.to_string(),
        title: format!("{run}: water surface elevation at the gauges"),
        panels: vec![Panel::Xy(XyPanel {
            caption: "eta(t): the highest water of the grid column at the gauge".into(),
            x_label: "t (s)".into(),
            y_label: "eta (m)".into(),
            x_range: None,
            y_range: None,
            layers,
            legend: Some(SeriesLabelPosition::UpperRight),
            right_gutter: 0,
        })],
        columns: 1,
        panel_size: (900, 480),
    }
}

/// The frames of the animation of `surfaces` (one per frame of it): the
/// free surface, and each reference profile on the frame nearest its
/// t_exp - shift.
pub fn animation_frames(surfaces: &RunSurfaces, run: &str) -> Vec<Figure> {
    let window = surfaces.spec.window();
    let mut profiles_on: Vec<Vec<Layer>> = vec![Vec::new(); surfaces.frames.len()];
    let mut top = window[3];
    if let (Some(reference), Some(shift)) = (&surfaces.reference, surfaces.shift) {
        for profile in &reference.profiles {
            let t_sim = profile.time - shift;
            let nearest = (0..surfaces.frames.len()).min_by(|&a, &b| {
                let d = |k: usize| (surfaces.frames[k].t - t_sim).abs();
                d(a).total_cmp(&d(b))
            });
            let Some(k) = nearest else { continue };
            top = top.max(profile.y_max());
            profiles_on[k].push(Layer::Lines {
                label: format!(
                    "{} at t_exp = {:.3} s (t_sim {:.4} s)",
                    reference.name, profile.time, t_sim
                ),
                lines: vec![profile.points().map(|p| (p[0], p[1])).collect()],
                color: series_color(1),
                width: 2,
            });
        }
    }
    let count = surfaces.frames.len();
    surfaces
        .frames
        .iter()
        .zip(profiles_on)
        .enumerate()
        .map(|(k, (frame, profiles))| {
            let mut layers = profiles;
            layers.push(Layer::Lines {
                label: "free surface (dummy nodes)".into(),
                lines: frame
                    .surface
                    .iter()
                    .map(|line| line.iter().map(|p| (p[0], p[1])).collect())
                    .collect(),
                color: RGBColor(0, 114, 178),
                width: 2,
            });
            Figure {
                stem: "surface".into(),
                title: format!(
                    "{run}: free surface at t = {} s ({} of {count})",
                    frame.t_dump.unwrap_or(frame.t),
                    k + 1
                ),
                panels: vec![Panel::Xy(XyPanel {
                    caption: String::new(),
                    x_label: "x (m)".into(),
                    y_label: "y (m)".into(),
                    x_range: Some((window[0], window[1])),
                    y_range: Some((0.0, top)),
                    layers,
                    legend: Some(SeriesLabelPosition::UpperRight),
                    right_gutter: 0,
                })],
                columns: 1,
                panel_size: FRAME_SIZE,
            }
        })
        .collect()
}

/// Writes the animation of `surfaces` (run `run`) to `path` as a GIF.
pub fn write_surface_animation(
    path: &Path,
    surfaces: &RunSurfaces,
    run: &str,
) -> Result<(), ReportError> {
    crate::plot::render_animation(&animation_frames(surfaces, run), path, FRAME_MS)
}

#[cfg(test)]
mod tests {
    use super::*;
    use wetbed_postproc::{GridSpec, SurfaceFrame, SurfaceParams};

    /// Frames at 0.1, 0.2 and 0.3 s; Stoker profiles at 0.143 and 0.343 s
    /// with the shift 0.043 s belong at 0.1 and 0.3 s.
    fn surfaces() -> RunSurfaces {
        let frame = |t: f64| SurfaceFrame {
            t,
            dump: None,
            t_dump: Some(t + 2e-5),
            eta: vec![Some(0.04); 3],
            surface: vec![vec![[0.0, 0.04], [2.0, 0.04]]],
        };
        RunSurfaces {
            spec: GridSpec::from_window([0.0, 2.0, 0.0, 0.16], 1.0).unwrap(),
            d0: 0.01,
            params: SurfaceParams::for_spacing(0.01, None, None).unwrap(),
            reference: Some(wetbed_reference::resolve("stoker:0.143,0.343", 0.038).unwrap()),
            shift: Some(0.043),
            dump_files: vec!["a".into(), "b".into(), "c".into()],
            frames: vec![frame(0.1), frame(0.2), frame(0.3)],
        }
    }

    fn labels(figure: &Figure) -> Vec<String> {
        let Panel::Xy(panel) = &figure.panels[0] else {
            panic!("an x-y panel")
        };
        panel
            .layers
            .iter()
            .map(|l| match l {
                Layer::Lines { label, .. } => label.clone(),
                _ => panic!("lines only"),
            })
            .collect()
    }

    #[test]
    fn each_profile_is_drawn_on_the_frame_nearest_its_time() {
        let frames = animation_frames(&surfaces(), "run");
        assert_eq!(frames.len(), 3);
        assert_eq!(
            labels(&frames[0]),
            [
                "stoker:0.143,0.343 at t_exp = 0.143 s (t_sim 0.1000 s)",
                "free surface (dummy nodes)"
            ]
        );
        assert_eq!(labels(&frames[1]), ["free surface (dummy nodes)"]);
        assert!(labels(&frames[2])[0].contains("t_exp = 0.343 s"));
        assert_eq!(
            frames[1].title,
            "run: free surface at t = 0.20002 s (2 of 3)"
        );
    }

    #[test]
    fn the_animation_is_a_gif_with_one_image_per_frame() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join(ANIMATION_FILE);
        write_surface_animation(&path, &surfaces(), "run").unwrap();
        let gif = std::fs::read(&path).unwrap();
        assert!(gif.starts_with(b"GIF89a"));
        // One graphic control extension (the delay) per frame.
        assert_eq!(gif.windows(3).filter(|w| w == b"\x21\xf9\x04").count(), 3);
        let mut frames = animation_frames(&surfaces(), "run");
        frames[1].panel_size = (10, 10);
        let err = crate::plot::render_animation(&frames, &path, 100).unwrap_err();
        assert!(
            err.to_string()
                .contains("the frames of a GIF share one size"),
            "{err}"
        );
        let empty = crate::plot::render_animation(&[], &path, 100).unwrap_err();
        assert!(empty.to_string().contains("at least one frame"), "{empty}");
    }
}
