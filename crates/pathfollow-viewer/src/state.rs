//! What the viewer reports of itself: to its platform ([`Report`]: frames, the adapter,
//! the status line, the title) and, for tests and tools, where the editor stands
//! ([`EditState`]), one `Serialize` type that the page writes into its status element's
//! attributes and the desktop into the file named by `PATHFOLLOW_VIEWER_STATE`.

use std::sync::Arc;

use eframe::egui;
use pathfollow_core::frames::Method;
use pathfollow_core::numerics::rotation_angle_between;
use serde::{Serialize, Serializer};

use crate::Viewer;

/// What the app tells its platform: frames drawn, the adapter, the picture asked for, and
/// the status line (`ready: ...` or `error: ...`) that the web page shows for people and
/// programs.
#[derive(Debug, Clone, Default)]
pub struct Report {
    /// Frames drawn.
    pub frames: u64,
    /// Seconds since the first frame.
    pub seconds: f64,
    /// The graphics adapter.
    pub adapter: String,
    /// The window's picture as PNG, where one was asked for.
    pub screenshot: Option<Vec<u8>>,
    /// `ready: N control points, M segments, METHOD` once a scene is drawn, or `error:
    /// FILE:LINE: message` after a failed load.
    pub status: String,
    /// The window's title: the file's name, marked while edits are unsaved.
    pub title: String,
    /// Frames drawn while a gesture moved points (a drag), and their seconds: the editor's
    /// frame rate.
    pub drag_frames: u64,
    /// Seconds of those frames.
    pub drag_seconds: f64,
    /// Where the editor stands, for tests and tools (the page's status attributes).
    pub edit: EditState,
    /// Milliseconds in each phase of the frames so far (`bench/web.sh` reads them).
    pub phases: crate::Phases,
}

/// Every method's flips, `u` (shared: a long path has thousands, the same from one frame to
/// the next).
pub type Flips = Arc<Vec<(Method, f64)>>;

/// Where the editor stands, and the interpolated keys shown, for tests and tools. As JSON:
/// `{"points": [[x, y] or null, ...], "selected": [i, ...], "edits": n, "dirty": b,
/// "edit": b, "keys": {...} or null, "flips": [{"method": M, "u": U}, ...], "influence":
/// {M: {"from": U, "to": U, "tail_roll_deg": A}, ...} or null, "announcements": [line,
/// ...], "readout": b, "camera": C, "objects": n}`; each field alone is the
/// page's attribute of its name.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct EditState {
    /// Every control point's place in the first 3D view.
    pub points: Points,
    /// The selected indices, increasing.
    pub selected: Vec<usize>,
    /// Steps applied (undo lowers it).
    pub edits: usize,
    /// Whether there are unsaved edits.
    pub dirty: bool,
    /// Whether edit mode is on.
    #[serde(rename = "edit")]
    pub on: bool,
    /// The interpolated keys the object is drawn at, where they are on.
    pub keys: Option<KeysShown>,
    /// Every method's flips (`pathfollow compare`'s).
    pub flips: FlipList,
    /// What the last gesture did to each method.
    pub influence: Influence,
    /// The panel's lines of flips born and gone while editing, newest last.
    pub announcements: Vec<String>,
    /// Whether every row of the readout shows inside the window.
    pub readout: bool,
    /// The camera the views are seen by: `orbit`, `chase`, `seat`, `path` or `fixed`.
    pub camera: &'static str,
    /// The copies of the object on the path (1: the object alone).
    pub objects: u32,
}

/// Control points' places, `[x, y]` in points (the page's CSS pixels) from the window's top
/// left, `None` behind the camera or off the view; written to a tenth of a point (the
/// state of a 100,000-point path is 200,000 such numbers, written during drags).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Points(pub Vec<Option<[f32; 2]>>);

/// Every method's flips, `u`, as `[{"method": M, "u": U}, ...]` (shared: a long path has
/// thousands, the same from one frame to the next, so their JSON is made once a list).
#[derive(Debug, Clone, Default)]
pub struct FlipList(pub Flips);

impl PartialEq for FlipList {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0) || self.0 == other.0
    }
}

/// What the last gesture did to each method (empty before the first), as `{M: {"from": U,
/// "to": U, "tail_roll_deg": A}, ...}` (`from` and `to` null where nothing changed), `null`
/// before the first edit.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Influence(pub Vec<ChangeShown>);

/// The interpolated keys shown (the panel's choice) and what they do at the object.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KeysShown {
    /// `euler`, `nlerp`, `slerp` or `squad`.
    pub way: &'static str,
    /// Keys a segment.
    pub per_segment: usize,
    /// The Euler sequence, as SciPy writes it.
    pub sequence: String,
    /// The angle between the interpolated and the exact orientation of the method shown,
    /// at the object, degrees to a thousandth.
    pub error_deg: f64,
}

/// One method's part of what the last gesture did ([`EditState::influence`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ChangeShown {
    /// The method.
    pub method: Method,
    /// Where its frames changed, `u` from and to.
    pub changed: Option<(f64, f64)>,
    /// The roll of a tail that only rolled, degrees.
    pub tail_roll_deg: Option<f64>,
}

/// `v` to a tenth (`-12.3`), written by integer arithmetic: the state of a 100,000-point
/// path is 200,000 such numbers, written during drags (a float's formatting cost a tenth of
/// a drag frame).
fn push_tenths(out: &mut String, v: f32) {
    let tenths = (f64::from(v) * 10.0).round() as i64;
    if tenths < 0 {
        out.push('-');
    }
    let mut a = tenths.unsigned_abs();
    // the digits backwards, the tenth first
    let mut digits = [0u8; 24];
    let mut n = 0;
    loop {
        digits[n] = b'0' + (a % 10) as u8;
        n += 1;
        a /= 10;
        if a == 0 && n >= 2 {
            break;
        }
    }
    for (i, &d) in digits[..n].iter().enumerate().rev() {
        out.push(char::from(d));
        if i == 1 {
            out.push('.');
        }
    }
}

impl Points {
    /// The places as a JSON array, each coordinate to a tenth (`null` for a point not
    /// shown).
    fn json(&self) -> String {
        let mut out = String::with_capacity(self.0.len() * 16 + 2);
        out.push('[');
        for (i, p) in self.0.iter().enumerate() {
            if i > 0 {
                out.push(',');
            }
            match p {
                Some([x, y]) => {
                    out.push('[');
                    push_tenths(&mut out, *x);
                    out.push(',');
                    push_tenths(&mut out, *y);
                    out.push(']');
                }
                None => out.push_str("null"),
            }
        }
        out.push(']');
        out
    }
}

/// Written by `push_tenths` into JSON text, which serde_json takes as it is (a raw value:
/// the state is written with serde_json).
impl Serialize for Points {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        serde_json::value::RawValue::from_string(self.json())
            .map_err(serde::ser::Error::custom)?
            .serialize(s)
    }
}

/// The last list of flips written and its JSON: the state is written up to ten times a
/// second during a drag, and a long path's thousands of flips stay the same meanwhile.
static FLIPS_WRITTEN: std::sync::Mutex<Option<(Flips, Box<serde_json::value::RawValue>)>> =
    std::sync::Mutex::new(None);

impl Serialize for FlipList {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        struct Flip {
            method: Method,
            u: f64,
        }
        let mut written = FLIPS_WRITTEN
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if let Some((flips, json)) = written.as_ref()
            && Arc::ptr_eq(flips, &self.0)
        {
            return json.serialize(s);
        }
        let list: Vec<Flip> = self
            .0
            .iter()
            .map(|&(method, u)| Flip { method, u })
            .collect();
        let json = serde_json::value::to_raw_value(&list).map_err(serde::ser::Error::custom)?;
        let result = json.serialize(s);
        *written = Some((self.0.clone(), json));
        result
    }
}

impl Serialize for Influence {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        #[derive(Serialize)]
        struct Change {
            from: Option<f64>,
            to: Option<f64>,
            tail_roll_deg: Option<f64>,
        }
        if self.0.is_empty() {
            return s.serialize_none();
        }
        s.collect_map(self.0.iter().map(|c| {
            let change = Change {
                from: c.changed.map(|c| c.0),
                to: c.changed.map(|c| c.1),
                tail_roll_deg: c.tail_roll_deg,
            };
            (c.method.name(), change)
        }))
    }
}

/// `value` as JSON (`null` where it cannot be: every type here can).
#[must_use]
pub(crate) fn json(value: &impl Serialize) -> String {
    serde_json::to_string(value).unwrap_or_else(|_| "null".to_owned())
}

impl Viewer {
    /// The interpolated keys shown and their error at the object, where they are on.
    fn keys_shown(&self) -> Option<KeysShown> {
        let (Some(l), Some(keyed)) = (&self.session.loaded, &self.interpolated) else {
            return None;
        };
        let u = self.session.u(&l.path, &self.playback);
        let method = self.settings.method;
        let exact = l.methods.get(method).at(u).rotation;
        let error = rotation_angle_between(keyed.at(method, u), exact);
        // what the keys drawn were made with (the panel's choice reaches them next frame)
        let (way, per_segment, sequence) = keyed.made_with();
        Some(KeysShown {
            way: way.name(),
            per_segment,
            sequence: sequence.to_string(),
            error_deg: (error.to_degrees() * 1e3).round() / 1e3,
        })
    }

    /// Where the editor stands now, every point's place only where a test or tool reads
    /// it.
    fn edit_state(&self) -> Option<EditState> {
        let session = &self.session;
        let e = session.editor.as_ref()?;
        let points = if self.platform.reports_edit_state() {
            e.projected(0)
                .iter()
                .map(|p| p.map(|p| [p.x, p.y]))
                .collect()
        } else {
            Vec::new()
        };
        let influence = session
            .influence
            .iter()
            .flat_map(|r| &r.methods)
            .map(|m| ChangeShown {
                method: m.method,
                changed: m.changed,
                tail_roll_deg: m.tail_roll_deg,
            })
            .collect();
        Some(EditState {
            points: Points(points),
            selected: e.selected(),
            edits: e.edits(),
            dirty: e.dirty(),
            on: e.on,
            keys: self.keys_shown(),
            flips: FlipList(
                session
                    .loaded
                    .as_ref()
                    .map(|l| l.analysis.flips.clone())
                    .unwrap_or_default(),
            ),
            influence: Influence(influence),
            announcements: session.announcements.clone(),
            readout: self.readout_shown,
            camera: self.settings.shot.camera_name(),
            objects: self.settings.shot.objects,
        })
    }

    /// This frame's report: frames and seconds (`elapsed` since the first, `dt` this one),
    /// the status line, the title, drag frames, the editor's state and the adapter.
    pub(crate) fn report_frame(
        &mut self,
        ctx: &egui::Context,
        frame: &eframe::Frame,
        elapsed: f64,
        dt: f64,
    ) {
        let status = self.status();
        let title = self.title(ctx);
        let edit = self.edit_state();
        let dragging = self.session.dragging();
        if let Ok(mut r) = self.report.lock() {
            r.frames += 1;
            r.phases.clone_from(&self.phases);
            r.seconds = elapsed;
            r.status = status;
            r.title = title;
            if dragging {
                r.drag_frames += 1;
                r.drag_seconds += dt;
            }
            if let Some(edit) = edit {
                r.edit = edit;
            }
            if let Some(a) = frame.wgpu_render_state().map(|r| r.adapter.get_info()) {
                r.adapter = format!("{} ({:?})", a.name, a.backend);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tenths_are_written_as_the_formatter_writes_them() {
        for v in [0.0f32, 5.0, 12.34, -3.96, 1279.95, -0.04, 0.06, 99999.9] {
            let mut out = String::new();
            push_tenths(&mut out, v);
            let expected = format!("{:.1}", (f64::from(v) * 10.0).round() / 10.0);
            // the formatter keeps the sign of a negative zero
            assert_eq!(out, expected.replace("-0.0", "0.0"), "{v}");
        }
    }

    #[test]
    fn the_state_reads_back_as_json_with_points_to_a_tenth() {
        let state = EditState {
            points: Points(vec![Some([12.34, -0.04]), None, Some([1279.95, 5.0])]),
            selected: vec![0, 2],
            edits: 3,
            dirty: true,
            on: true,
            keys: None,
            flips: FlipList(Arc::new(vec![(Method::WorldUp, 1.5)])),
            influence: Influence(vec![ChangeShown {
                method: Method::Rmf,
                changed: Some((1.0, 2.0)),
                tail_roll_deg: None,
            }]),
            announcements: vec!["frenet: flip born at u 1.60".into()],
            readout: true,
            camera: "seat",
            objects: 3,
        };
        let v: serde_json::Value = serde_json::from_str(&json(&state)).unwrap();
        assert_eq!(v["points"][0][0].as_f64().unwrap() as f32, 12.3);
        assert_eq!(v["points"][0][1].to_string(), "0.0");
        assert!(v["points"][1].is_null());
        assert_eq!(
            v["points"][2][0].as_f64().unwrap() as f32,
            1279.9,
            "1279.95 in f32 is 1279.9499..."
        );
        assert_eq!(v["selected"], serde_json::json!([0, 2]));
        assert_eq!(v["edit"], true);
        assert_eq!(
            v["flips"],
            serde_json::json!([{"method": "world-up", "u": 1.5}])
        );
        assert_eq!(v["influence"]["rmf"]["from"], 1.0);
        assert!(v["influence"]["rmf"]["tail_roll_deg"].is_null());
        assert_eq!(json(&state.flips), v["flips"].to_string());
        assert_eq!(v["announcements"][0], "frenet: flip born at u 1.60");
        let empty = EditState::default();
        let v: serde_json::Value = serde_json::from_str(&json(&empty)).unwrap();
        assert!(v["influence"].is_null() && v["keys"].is_null());
    }
}
