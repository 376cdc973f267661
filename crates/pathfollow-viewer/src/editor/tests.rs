//! The editor without a window: every verb and its undo to the bit, a gesture as one step,
//! the history's bound, the selection after insert and delete.

use glam::{DVec3, Vec2};
use pathfollow_core::edit::{ControlPoint, History, Polygon};
use pathfollow_core::frames::{EveryMethod, FrameOptions, Method};
use pathfollow_core::{Path, UniformCubicBSpline};
use pathfollow_render::Camera;

use super::geometry::{Axis, ScreenRect, ViewGeometry};
use super::{Edited, Editor};

/// A bent open path of 8 points, in the plane `y = 0` but for a bump.
fn path() -> Path {
    let points = (0..8)
        .map(|i| {
            let x = f64::from(i);
            DVec3::new(x, if i == 4 { 0.5 } else { 0.0 }, (x * 0.8).sin())
        })
        .collect();
    Path::new(UniformCubicBSpline::new(points, false).unwrap())
}

/// An 800x600 view of `path` from above, its handles projected into the editor.
fn view_of(path: &Path, editor: &mut Editor) -> ViewGeometry {
    let (lo, hi) = path.curve().bounding_box();
    let camera = Camera::framing(lo, hi, DVec3::new(0.0, 1.0, 0.3), 800.0 / 600.0);
    let rect = ScreenRect {
        min: Vec2::ZERO,
        max: Vec2::new(800.0, 600.0),
    };
    let view = ViewGeometry::new(rect, camera, (800, 600));
    editor.project(0, &view);
    view
}

/// The test path, every method on it, an editor of it in edit mode and its view.
fn setup() -> (Path, EveryMethod, Editor, ViewGeometry) {
    let path = path();
    let methods = EveryMethod::new(&path, &FrameOptions::default());
    let mut editor = Editor::new(Polygon::of_path(&path), true);
    let view = view_of(&path, &mut editor);
    (path, methods, editor, view)
}

/// What the editor reads of `path` and its `methods`, rmf's frame shown.
fn edited<'a>(path: &'a Path, methods: &'a EveryMethod) -> Edited<'a> {
    Edited {
        path,
        methods,
        method: Method::Rmf,
        model_size: 0.5,
    }
}

/// The polygon's bits: points, tilts and whether it is closed.
fn bits(p: &Polygon) -> (Vec<[u64; 3]>, Option<Vec<u64>>, bool) {
    let points = p
        .points()
        .iter()
        .map(|v| v.to_array().map(f64::to_bits))
        .collect();
    let tilts = p.tilts().map(|t| t.iter().map(|d| d.to_bits()).collect());
    (points, tilts, p.is_closed())
}

/// Where point `i` shows in the view.
fn handle(editor: &Editor, i: usize) -> Vec2 {
    editor.projected(0)[i].expect("the point is in the view")
}

/// Applies `verb` to a fresh editor with point 3 selected: it is one step, and its undo
/// gives the polygon back to the bit, its redo the edited one.
fn one_step_undone(name: &str, verb: impl FnOnce(&mut Editor, &Path, &EveryMethod)) {
    one_step_undone_after(name, |_| {}, verb);
}

/// [`one_step_undone`] on an editor that `prepare` changed first (its steps forgotten, its
/// state the one saved).
fn one_step_undone_after(
    name: &str,
    prepare: impl FnOnce(&mut Editor),
    verb: impl FnOnce(&mut Editor, &Path, &EveryMethod),
) {
    let path = path();
    let methods = EveryMethod::new(&path, &FrameOptions::default());
    let mut editor = Editor::new(Polygon::of_path(&path), true);
    view_of(&path, &mut editor);
    editor.selected.insert(3);
    prepare(&mut editor);
    editor.history = History::default();
    editor.saved_state = editor.history.state();
    let before = bits(editor.polygon());
    verb(&mut editor, &path, &methods);
    let after = bits(editor.polygon());
    assert_ne!(after, before, "{name} changed nothing");
    assert_eq!(editor.edits(), 1, "{name} is one step");
    assert!(editor.dirty() && editor.take_changed().is_some(), "{name}");
    editor.undo();
    assert_eq!(bits(editor.polygon()), before, "{name} undone");
    assert!(!editor.dirty(), "{name} undone is as loaded");
    editor.redo();
    assert_eq!(bits(editor.polygon()), after, "{name} redone");
}

#[test]
fn every_verb_is_one_step_undone_to_the_bit() {
    one_step_undone("insert", |e, path, _| e.insert_at(path, 2.25));
    one_step_undone("delete", |e, _, _| e.delete());
    one_step_undone("subdivide", |e, _, _| e.subdivide());
    one_step_undone("close", |e, _, _| e.toggle_closed());
    one_step_undone("reverse", |e, _, _| e.reverse());
    one_step_undone("tilt step", |e, _, _| e.step_tilt(1.0));
    one_step_undone_after("tilt = 0", |e| e.step_tilt(1.0), |e, _, _| e.zero_tilts());
    one_step_undone("auto-bank", |e, path, _| e.auto_bank(path));
    one_step_undone("typed", |e, _, _| {
        let mut p = e.polygon.point(3);
        p.position.x += 0.25;
        e.type_point(3, p);
        p.tilt_deg = 12.5;
        e.type_point(3, p);
        e.end_typing();
    });
    one_step_undone("drag", |e, _, methods| {
        let path = methods.path().clone();
        let view = view_of(&path, e);
        let shown = edited(&path, methods);
        let from = handle(e, 3);
        e.begin_drag(0, from, false, view, &shown);
        for k in 1..=5 {
            e.drag_to(from + Vec2::new(6.0 * k as f32, -4.0 * k as f32), false);
        }
        e.end_drag(0);
    });
    one_step_undone("extrude", |e, path, _| {
        let mut end = Editor::new(Polygon::of_path(path), true);
        let view = view_of(path, &mut end);
        e.last_view = Some(view);
        e.selected.clear();
        e.selected.insert(7);
        e.begin_key_move(Vec2::new(400.0, 300.0), true);
        e.follow(Vec2::new(430.0, 320.0), None);
        e.commit();
    });
}

#[test]
fn a_drag_moves_the_grabbed_point_with_the_pointer_as_one_step() {
    let (path, methods, mut editor, view) = setup();
    let shown = edited(&path, &methods);
    let from = handle(&editor, 5);
    editor.begin_drag(0, from, false, view, &shown);
    assert!(editor.dragging());
    let to = from + Vec2::new(40.0, 25.0);
    editor.drag_to(from + Vec2::new(10.0, 5.0), false);
    editor.drag_to(to, false);
    editor.end_drag(0);
    assert!(!editor.dragging());
    assert_eq!(editor.selected(), [5]);
    assert_eq!(editor.edits(), 1, "the whole drag is one step");
    assert_eq!(editor.history.steps()[0].label, "move point 5");
    // the point is under the pointer where the drag ended, the others stayed
    editor.project(0, &view);
    assert!(
        handle(&editor, 5).distance(to) < 0.5,
        "{}",
        handle(&editor, 5)
    );
    let original = Polygon::of_path(&path);
    for i in (0..8).filter(|&i| i != 5) {
        assert_eq!(editor.polygon().points()[i], original.points()[i]);
    }
    // G: a move by key in the view the pointer is in, locked to an axis
    editor.hover(0, view, Some(to));
    editor.begin_key_move(to, false);
    editor.lock_axis(Axis::Y);
    editor.follow(to + Vec2::new(30.0, -30.0), None);
    editor.commit();
    let before = original.points()[5];
    let moved = editor.polygon().points()[5];
    assert_eq!(editor.edits(), 2);
    assert_eq!(editor.history.steps()[1].label, "move 1 points");
    assert!(moved.y != before.y, "{moved} from {before}");
}

#[test]
fn a_cancelled_gesture_leaves_no_step_and_no_change() {
    let (path, methods, mut editor, view) = setup();
    let shown = edited(&path, &methods);
    let before = bits(editor.polygon());
    let from = handle(&editor, 2);
    editor.begin_drag(0, from, false, view, &shown);
    editor.drag_to(from + Vec2::new(50.0, 0.0), false);
    assert_ne!(bits(editor.polygon()), before);
    editor.undo(); // during a gesture: cancels it
    assert_eq!(bits(editor.polygon()), before);
    assert_eq!(editor.edits(), 0);
}

#[test]
fn a_box_selects_what_it_holds_and_a_click_selects_one() {
    let (path, methods, mut editor, view) = setup();
    let shown = edited(&path, &methods);
    let (a, b) = (handle(&editor, 1), handle(&editor, 3));
    let corner = |p: Vec2, q: Vec2| p.min(q) - Vec2::splat(3.0);
    let far = |p: Vec2, q: Vec2| p.max(q) + Vec2::splat(3.0);
    // a box from empty space around points 1 to 3 (the view looks from above: in order)
    let start = corner(a, b) - Vec2::new(0.0, 40.0);
    editor.begin_drag(0, start, false, view, &shown);
    editor.drag_to(far(a, b) + Vec2::new(0.0, 40.0), false);
    editor.end_drag(0);
    let selected = editor.selected();
    assert!(
        selected.contains(&1) && selected.contains(&3),
        "{selected:?}"
    );
    assert_eq!(editor.edits(), 0, "selecting is no step");
    editor.click(0, handle(&editor, 6), false);
    assert_eq!(editor.selected(), [6]);
    editor.click(0, handle(&editor, 2), true);
    assert_eq!(editor.selected(), [2, 6]);
    editor.select_all();
    assert_eq!(editor.selected().len(), 8);
    editor.select_none();
    assert!(editor.selected().is_empty());
}

#[test]
fn the_selection_follows_insert_and_delete() {
    let path = path();
    let mut editor = Editor::new(Polygon::of_path(&path), true);
    editor.insert_at(&path, 2.5);
    let [inserted] = editor.selected()[..] else {
        panic!(
            "one point selected after an insert: {:?}",
            editor.selected()
        );
    };
    assert_eq!(editor.polygon().len(), 9);
    assert!((3..=5).contains(&inserted), "{inserted}");
    editor.delete();
    assert!(editor.selected().is_empty());
    assert_eq!(editor.polygon().len(), 8);
    // the last point selected, then the one before deleted: the selection stays in range
    editor.selected.insert(7);
    editor.undo(); // the delete
    editor.undo(); // the insert: 8 points again, index 7 still there
    assert_eq!(editor.polygon().len(), 8);
    assert!(editor.selected().iter().all(|&i| i < 8));
    editor.selected.clear();
    editor.selected.insert(7);
    editor.selected.insert(6);
    editor.delete();
    assert_eq!(editor.polygon().len(), 6);
    editor.redo(); // nothing to redo after a new step
    assert_eq!(editor.polygon().len(), 6);
    editor.undo();
    assert_eq!(editor.polygon().len(), 8);
    // nothing selected: a verb that needs a selection says so and changes nothing
    editor.selected.clear();
    editor.step_tilt(1.0);
    assert_eq!(editor.edits(), 0);
    assert!(editor.message.as_ref().is_some_and(|(_, error)| *error));
}

#[test]
fn the_history_forgets_its_oldest_steps_past_its_bound() {
    // a long path: every subdivision stores the points it replaced
    let points = pathfollow_core::builtin::random_walk(300_000, 5, 1.0);
    let path = Path::new(UniformCubicBSpline::new(points, false).unwrap());
    let mut editor = Editor::new(Polygon::of_path(&path), true);
    let first = bits(editor.polygon());
    // 300k + 600k points, then 600k + 1.2M: more than the bound together
    editor.subdivide();
    editor.subdivide();
    let stored: usize = editor
        .history
        .steps()
        .iter()
        .flat_map(|s| &s.edits)
        .map(|e| e.stored_points())
        .sum();
    assert!(stored <= History::MAX_STORED_POINTS, "{stored}");
    assert_eq!(
        editor.history.steps().len(),
        1,
        "the oldest step is forgotten"
    );
    // what is kept still undoes to the bit, and the state before the forgotten step is
    // out of reach
    let kept = editor.history.steps().len();
    for _ in 0..kept {
        editor.undo();
    }
    assert_ne!(bits(editor.polygon()), first);
    editor.undo();
    assert_eq!(editor.history.applied(), 0);
    assert!(
        editor.dirty(),
        "the file's state is forgotten: not as loaded"
    );
}

#[test]
fn a_tilt_ring_turn_adds_the_tilt_channel_in_its_one_step() {
    let (path, methods, mut editor, view) = setup();
    let shown = edited(&path, &methods);
    assert!(editor.polygon().tilts().is_none());
    editor.selected.insert(4);
    let (_, ring) = editor.ring(&shown).expect("one point selected");
    let knob = view.project(ring.knob()).expect("the knob shows");
    editor.begin_drag(0, knob, false, view, &shown);
    let beside = view.project(ring.point(0.3)).expect("the ring shows");
    editor.drag_to(beside, true);
    editor.end_drag(0);
    let tilt = editor.polygon().point(4).tilt_deg;
    assert!(tilt != 0.0 && tilt % 5.0 == 0.0, "snapped to 5°: {tilt}");
    assert_eq!(editor.edits(), 1);
    editor.undo();
    assert!(
        editor.polygon().tilts().is_none(),
        "the channel goes with the step"
    );
    assert_eq!(
        editor.polygon().point(4),
        ControlPoint {
            tilt_deg: 0.0,
            ..Polygon::of_path(&path).point(4)
        }
    );
}

#[test]
fn the_fields_show_what_the_selection_shares_and_nothing_without_one() {
    let (_path, _methods, mut editor, _view) = setup();
    assert_eq!(
        editor.shared_numbers(),
        [None; 4],
        "no selection: no numbers"
    );
    editor.click(0, handle(&editor, 6), false);
    let [x, y, _, tilt] = editor.shared_numbers();
    assert_eq!((x, y, tilt), (Some(6.0), Some(0.0), Some(0.0)));
    // points 2 and 6 share y and the tilt, not x or z
    editor.click(0, handle(&editor, 2), true);
    assert_eq!(editor.selected(), [2, 6]);
    assert_eq!(editor.shared_numbers(), [None, Some(0.0), None, Some(0.0)]);
}

#[test]
fn a_gesture_tells_each_flip_born_or_gone_once() {
    use crate::files::{Files, Source};
    use crate::playback::Playback;
    use crate::session::Session;
    use pathfollow_io::scene::NamedBytes;

    // a planar S: frenet's frame jumps at its two inflections (u 0.5 and 2.5)
    let bytes = b"0 0 0\n1 0 0\n2 0 1\n3 0 1\n4 0 0\n5 0 0\n".to_vec();
    let source = Source::Bytes(NamedBytes {
        name: "s.txt".into(),
        bytes,
    });
    let mut session = Session::new(
        Files::new(Some(source), false, None),
        true,
        crate::this_analyst(),
    );
    let mut playback = Playback::default();
    let mut type_point = |session: &mut Session, y: f64, z: f64| {
        let editor = session.editor.as_mut().unwrap();
        let mut p = editor.polygon.point(5);
        (p.position.y, p.position.z) = (y, z);
        editor.type_point(5, p);
        session.apply_edit(&mut playback);
    };
    // one typing gesture: out of the plane (the flip at 2.5 goes), back into it (it comes
    // back), then along the plane (the flip moves a little)
    for (y, z) in [
        (0.1, 0.0),
        (0.2, 0.0),
        (0.1, 0.0),
        (0.0, 0.0),
        (0.0, 0.05),
        (0.0, 0.1),
    ] {
        type_point(&mut session, y, z);
        let lines = &session.announcements;
        let mut unique = lines.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(unique.len(), lines.len(), "no line repeats: {lines:?}");
        if y > 0.0 {
            assert_eq!(lines, &["frenet: flip gone (was u 2.50)"], "at y {y}");
        }
    }
    // the flip that went and came back, and moved, is no news
    assert!(
        session.announcements.is_empty(),
        "{:?}",
        session.announcements
    );
    session.editor.as_mut().unwrap().end_typing();
    type_point(&mut session, 0.0, 0.1); // no change: ends the gesture
    assert!(session.announcements.is_empty());
    // a second gesture: the flip (moved to 2.48) goes, and that is told once
    type_point(&mut session, 0.3, 0.1);
    type_point(&mut session, 0.4, 0.1);
    assert_eq!(
        session.announcements,
        ["frenet: flip gone (was u 2.48)"],
        "{:?}",
        session.announcements
    );
}

#[test]
fn a_long_path_is_analysed_off_the_frame_and_its_edits_after_the_gesture() {
    use crate::analysis::Analysis;
    use crate::files::{Files, Source};
    use crate::playback::Playback;
    use crate::session::Session;
    use pathfollow_io::scene::NamedBytes;

    let points = pathfollow_core::builtin::random_walk(6000, 7, 1.0);
    let text: String = points
        .iter()
        .map(|p| format!("{} {} {}\n", p.x, p.y, p.z))
        .collect();
    let source = Source::Bytes(NamedBytes {
        name: "walk.txt".into(),
        bytes: text.into_bytes(),
    });
    let mut session = Session::new(
        Files::new(Some(source), false, None),
        false,
        crate::this_analyst(),
    );
    // drawn at once, the analysis under way and said so
    assert!(session.analysing());
    assert!(
        session
            .status("rmf")
            .ends_with("; analysing the methods along the path")
    );
    let wait = |session: &mut Session| {
        let start = std::time::Instant::now();
        while !session.take_analysis() {
            assert!(start.elapsed().as_secs() < 120, "the analysis comes");
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
    };
    wait(&mut session);
    let l = session.loaded.as_ref().unwrap();
    assert!(!l.stale && !session.analysing());
    assert_eq!(l.analysis, Analysis::of(&l.methods));
    assert!(!l.analysis.flips.is_empty(), "a walk's frenet flips");
    assert!(session.status("rmf").ends_with("rmf"));
    // an edit keeps the analysis before until the new one comes, which is the edited path's
    let before = l.analysis.clone();
    let mut playback = Playback::default();
    let editor = session.editor.as_mut().unwrap();
    let mut p = editor.polygon.point(3000);
    p.position.y += 5.0;
    editor.type_point(3000, p);
    editor.end_typing();
    session.apply_edit(&mut playback);
    let l = session.loaded.as_ref().unwrap();
    assert!(l.stale && l.analysis == before && session.analysing());
    wait(&mut session);
    let l = session.loaded.as_ref().unwrap();
    assert!(!l.stale);
    assert_eq!(l.analysis, Analysis::of(&l.methods));
    assert_ne!(l.analysis, before);
}
