//! The web page: eframe's web runner on a canvas, the scene from the page's address
//! (`path=URL`, `model=URL`, fetched from the same site; `closed=1`, `method=M`,
//! `compare=1`, `u=U`, `camera=C` with a `path:` camera's file fetched too, `objects=N`, and
//! the others of `address`), files from the browser's picker or dropped on the page, downloads
//! of the animation (`.glb`) and the samples (`.csv`) computed in the page, and the status
//! line in the element `pathfollow-status` for people and programs.

use std::sync::{Arc, Mutex};

use eframe::egui;
use pathfollow_core::Orienter;
use pathfollow_core::frames::Method;
use pathfollow_io::scene::NamedBytes;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

mod address;
mod worker;

pub(crate) use worker::Workers;
pub use worker::analyse;

use address::{fetch, query};

use crate::files::{Delivery, Files, Role, Source};
use crate::platform::{ForDownload, Platform, Save};
use crate::{Report, Viewer, ViewerOptions};

/// The id of the status element the page must hold.
pub const STATUS_ID: &str = "pathfollow-status";

/// Opens the browser's file picker through the page's file input (the one way in for
/// people, programs and assistive technology alike), asking for `role`'s kind of file; the
/// chosen file arrives through the input's delivery. A page without the input gets a picker
/// of its own.
fn pick_file(delivery: Delivery, role: Role) {
    let input = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.get_element_by_id(FILE_INPUT_ID))
        .and_then(|e| e.dyn_into::<web_sys::HtmlInputElement>().ok());
    let Some(input) = input else {
        pick_file_alone(delivery, role);
        return;
    };
    let (accept, name) = match role {
        Role::Model => (MODEL_FILES, "model"),
        _ => (PATH_FILES, "path"),
    };
    let _ = input.set_attribute("accept", accept);
    let _ = input.set_attribute("data-role", name);
    input.set_value(""); // the same file again is a change
    // after this frame: the input's click event, dispatched inside eframe's frame, does not
    // open the browser's chooser (the click still carries the person's activation)
    let click = Closure::once_into_js(move || input.click());
    let opened = web_sys::window()
        .map(|w| w.set_timeout_with_callback_and_timeout_and_arguments_0(click.unchecked_ref(), 0));
    if !matches!(opened, Some(Ok(_))) {
        log::warn("cannot open the file chooser");
    }
}

/// What the page's file input offers when the panel asks for control points.
const PATH_FILES: &str = ".txt,.csv,.dat,text/plain";

/// What it offers when the panel asks for a model (with the files a model names).
const MODEL_FILES: &str = ".obj,.mtl,.stl,.glb,.gltf,.bin";

/// The browser's file picker without the page's input; the chosen file arrives through
/// `delivery` as `role`.
fn pick_file_alone(delivery: Delivery, role: Role) {
    wasm_bindgen_futures::spawn_local(async move {
        let mut dialog = rfd::AsyncFileDialog::new();
        if role == Role::Model {
            dialog = dialog.add_filter(
                "Models (OBJ, STL, glTF)",
                &["obj", "OBJ", "stl", "STL", "gltf", "glb", "GLB"],
            );
        }
        if let Some(file) = dialog.pick_file().await {
            let bytes = file.read().await;
            if let Ok(mut d) = delivery.lock() {
                d.push((
                    role,
                    NamedBytes {
                        name: file.file_name(),
                        bytes,
                    },
                ));
            }
        }
    });
}

/// The id of the page's file input: files given to it load as dropped ones do.
pub const FILE_INPUT_ID: &str = "pathfollow-file";

/// Wires the page's file input (if it has one) to `delivery`: each file chosen there loads
/// by its name (`.obj`: the model, else the control points).
fn wire_file_input(delivery: Delivery) {
    let Some(input) = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.get_element_by_id(FILE_INPUT_ID))
        .and_then(|e| e.dyn_into::<web_sys::HtmlInputElement>().ok())
    else {
        return;
    };
    let target = input.clone();
    let on_change = Closure::<dyn FnMut()>::new(move || {
        let Some(files) = target.files() else { return };
        // control points asked for by the panel load as such, whatever their name; the rest
        // by name (a model and the files it names)
        let role = match target.get_attribute("data-role").as_deref() {
            Some("path") if files.length() == 1 => Role::Path,
            _ => Role::ByName,
        };
        let _ = target.remove_attribute("data-role");
        for i in 0..files.length() {
            let Some(file) = files.get(i) else { continue };
            let delivery = delivery.clone();
            wasm_bindgen_futures::spawn_local(async move {
                let Ok(buffer) = wasm_bindgen_futures::JsFuture::from(file.array_buffer()).await
                else {
                    return;
                };
                let bytes = js_sys::Uint8Array::new(&buffer).to_vec();
                if let Ok(mut d) = delivery.lock() {
                    d.push((
                        role,
                        NamedBytes {
                            name: file.name(),
                            bytes,
                        },
                    ));
                }
            });
        }
    });
    input.set_onchange(Some(on_change.as_ref().unchecked_ref()));
    on_change.forget(); // lives as long as the page
    keep_keys_with_the_viewer(&input);
}

/// The page's own control `control` gives the keyboard back to the viewer: once it has done
/// its job (a click, a file chosen) the canvas has the focus again, and a key pressed while
/// the control has it goes to the viewer, but for the keys that work the control (Enter and
/// Space) and that move between controls (Tab).
fn keep_keys_with_the_viewer(control: &web_sys::HtmlElement) {
    let back = Closure::<dyn FnMut()>::new(focus_canvas);
    for event in ["click", "change"] {
        let _ = control.add_event_listener_with_callback(event, back.as_ref().unchecked_ref());
    }
    back.forget();
    let forward =
        Closure::<dyn FnMut(web_sys::KeyboardEvent)>::new(move |event: web_sys::KeyboardEvent| {
            if matches!(event.key().as_str(), "Enter" | " " | "Tab") {
                return;
            }
            let Some(canvas) = canvas() else { return };
            let init = web_sys::KeyboardEventInit::new();
            init.set_key(&event.key());
            init.set_code(&event.code());
            init.set_ctrl_key(event.ctrl_key());
            init.set_shift_key(event.shift_key());
            init.set_alt_key(event.alt_key());
            init.set_meta_key(event.meta_key());
            init.set_repeat(event.repeat());
            init.set_bubbles(true);
            init.set_cancelable(true);
            let Ok(again) =
                web_sys::KeyboardEvent::new_with_keyboard_event_init_dict(&event.type_(), &init)
            else {
                return;
            };
            event.prevent_default();
            let _ = canvas.focus();
            let _ = canvas.dispatch_event(&again);
        });
    for event in ["keydown", "keyup"] {
        let _ = control.add_event_listener_with_callback(event, forward.as_ref().unchecked_ref());
    }
    forward.forget();
}

/// The viewer's canvas (the page's only one).
fn canvas() -> Option<web_sys::HtmlElement> {
    web_sys::window()?
        .document()?
        .query_selector("canvas")
        .ok()
        .flatten()?
        .dyn_into()
        .ok()
}

/// Gives the keyboard to the viewer's canvas.
fn focus_canvas() {
    if let Some(canvas) = canvas() {
        let _ = canvas.focus();
    }
}

/// The id of the page's save button: a click downloads the edited control points.
pub const SAVE_BUTTON_ID: &str = "pathfollow-save";

/// Set by the page's save button, taken by the next frame.
static SAVE_ASKED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Whether there are unsaved edits, for the page's `beforeunload`.
static DIRTY: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Wires the page's save button (if it has one) and asks before the page is left with
/// unsaved edits (the browser's own "leave the page?" question).
fn wire_save_and_leave() {
    use std::sync::atomic::Ordering;
    let Some(window) = web_sys::window() else {
        return;
    };
    if let Some(button) = window
        .document()
        .and_then(|d| d.get_element_by_id(SAVE_BUTTON_ID))
        .and_then(|e| e.dyn_into::<web_sys::HtmlElement>().ok())
    {
        let on_click =
            Closure::<dyn FnMut()>::new(move || SAVE_ASKED.store(true, Ordering::SeqCst));
        button.set_onclick(Some(on_click.as_ref().unchecked_ref()));
        on_click.forget();
        keep_keys_with_the_viewer(&button);
    }
    let on_leave = Closure::<dyn FnMut(web_sys::BeforeUnloadEvent)>::new(
        move |event: web_sys::BeforeUnloadEvent| {
            if DIRTY.load(Ordering::SeqCst) {
                event.prevent_default();
                event.set_return_value("the path has unsaved edits");
            }
        },
    );
    // a listener of its own: eframe's runner has handlers on the window too
    let _ =
        window.add_event_listener_with_callback("beforeunload", on_leave.as_ref().unchecked_ref());
    on_leave.forget();
}

/// Sets the status element's editor attributes: `data-points` (every control point's
/// `[x, y]` in CSS pixels of the page, `null` where not shown), `data-selected`,
/// `data-edits`, `data-dirty`, `data-edit` (edit mode on), `data-keys` (the interpolated
/// keys shown, or `null`), `data-flips` (every method's flips, `[{"method", "u"}]`),
/// `data-influence` (what the last gesture did to each method), `data-announcements`
/// (the panel's lines of flips born and gone), `data-readout` (1 where every row of the
/// readout shows), `data-camera` (the camera's name) and `data-objects` (the copies of the
/// object on the path).
fn set_edit_attributes(state: &crate::EditState) {
    use crate::state::json;
    let Some(document) = web_sys::window().and_then(|w| w.document()) else {
        return;
    };
    let Some(e) = document.get_element_by_id(STATUS_ID) else {
        return;
    };
    // the views' points are relative to the canvas
    let (dx, dy) = document
        .query_selector("canvas")
        .ok()
        .flatten()
        .map(|c| {
            let r = c.get_bounding_client_rect();
            (r.left() as f32, r.top() as f32)
        })
        .unwrap_or_default();
    let shifted = crate::Points(
        state
            .points
            .0
            .iter()
            .map(|p| p.map(|[x, y]| [x + dx, y + dy]))
            .collect(),
    );
    let _ = e.set_attribute("data-points", &json(&shifted));
    let _ = e.set_attribute("data-selected", &format!("{:?}", state.selected));
    let _ = e.set_attribute("data-edits", &state.edits.to_string());
    let _ = e.set_attribute("data-dirty", if state.dirty { "1" } else { "0" });
    let _ = e.set_attribute("data-edit", if state.on { "1" } else { "0" });
    let _ = e.set_attribute("data-keys", &json(&state.keys));
    let _ = e.set_attribute("data-flips", &json(&state.flips));
    let _ = e.set_attribute("data-influence", &json(&state.influence));
    let _ = e.set_attribute("data-announcements", &json(&state.announcements));
    let _ = e.set_attribute("data-readout", if state.readout { "1" } else { "0" });
    let _ = e.set_attribute("data-camera", state.camera);
    let _ = e.set_attribute("data-objects", &state.objects.to_string());
}

/// Sets the status element's `data-notes`: what was wrong with the address's parameters,
/// as a JSON list of lines.
fn set_notes(notes: &[String]) {
    if let Some(e) = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.get_element_by_id(STATUS_ID))
    {
        let _ = e.set_attribute("data-notes", &crate::state::json(&notes));
    }
}

/// Sets the status element's text.
fn set_status(text: &str) {
    if let Some(e) = web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.get_element_by_id(STATUS_ID))
    {
        e.set_text_content(Some(text));
    }
}

/// Offers `bytes` as a download named `name`.
fn download(name: &str, mime: &str, bytes: &[u8]) -> Result<(), JsValue> {
    let array = js_sys::Uint8Array::from(bytes);
    let parts = js_sys::Array::of1(&array);
    let options = web_sys::BlobPropertyBag::new();
    options.set_type(mime);
    let blob = web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &options)?;
    let url = web_sys::Url::create_object_url_with_blob(&blob)?;
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or("no document")?;
    let a: web_sys::HtmlAnchorElement = document.create_element("a")?.dyn_into()?;
    a.set_href(&url);
    a.set_download(name);
    a.click();
    web_sys::Url::revoke_object_url(&url)
}

/// The page's way with files (the browser's file picker and files dropped on the page,
/// whose bytes arrive later through the files' delivery), and its downloads.
#[derive(Debug, Default)]
pub(crate) struct Page;

impl Platform for Page {
    fn files_ui(&mut self, files: &mut Files, ui: &mut egui::Ui) -> bool {
        let shown = |s: &str, none: &str| {
            if s.is_empty() {
                none.to_owned()
            } else {
                s.to_owned()
            }
        };
        let (path_text, model_text) = files.texts_mut();
        ui.label(format!("path: {}", shown(path_text, "the built-in spiral")));
        ui.label(format!(
            "model: {}",
            shown(model_text, "the built-in plane")
        ));
        ui.horizontal(|ui| {
            if ui.button("open control points…").clicked() {
                pick_file(files.delivery(), Role::Path);
            }
            if ui
                .button("open a model…")
                .on_hover_text("OBJ, STL, or glTF binary (.glb)")
                .clicked()
            {
                pick_file(files.delivery(), Role::Model);
            }
        });
        ui.small("or drop a path or a model (.obj, .stl, .gltf, .glb) on the page");
        // what is picked arrives later, through the delivery
        false
    }

    fn take_dropped(
        &mut self,
        files: &mut Files,
        dropped: Vec<Arc<dyn egui::DroppedFile + Send + Sync>>,
    ) -> bool {
        for file in dropped {
            let delivery = files.delivery();
            wasm_bindgen_futures::spawn_local(async move {
                let name = file.path().display().to_string();
                if let Ok(bytes) = file.bytes_async().await
                    && let Ok(mut d) = delivery.lock()
                {
                    d.push((Role::ByName, NamedBytes { name, bytes }));
                }
            });
        }
        false
    }

    fn reports_edit_state(&self) -> bool {
        true
    }

    /// A download of `NAME.txt`, NAME the file's the points came from (without its
    /// extension), or `path`.
    fn save(&mut self, save: &Save<'_>) -> Result<Option<Source>, String> {
        let name = save.to.map(Source::name).unwrap_or_default();
        let name = name.rsplit('/').next().unwrap_or_default();
        let stem = name.rsplit_once('.').map_or(name, |(stem, _)| stem);
        let stem = if stem.is_empty() { "path" } else { stem };
        let file = format!("{stem}.txt");
        download(&file, "text/plain", save.text.as_bytes())
            .map_err(|e| format!("cannot download {file}: {e:?}"))?;
        Ok(Some(Source::Bytes(NamedBytes {
            name: save.to.map_or(file, Source::name),
            bytes: save.text.as_bytes().to_vec(),
        })))
    }

    /// The animation as `.glb` and the samples as CSV of the scene and settings shown,
    /// made by the same entry points as `pathfollow export` and `pathfollow sample`.
    fn extras_ui(&mut self, ui: &mut egui::Ui, shown: &ForDownload<'_>) {
        ui.horizontal(|ui| {
            if ui.button("download .glb").clicked() {
                let methods = if shown.compare {
                    Method::ALL.to_vec()
                } else {
                    vec![shown.method]
                };
                let options = pathfollow_export::ExportOptions {
                    methods,
                    // the colours of the views
                    palette: pathfollow_export::Palette::PATHFOLLOW,
                    with_path: true,
                    curve_color: shown.curve_color,
                    ..pathfollow_export::ExportOptions::default()
                };
                let mut bytes = Vec::new();
                match pathfollow_export::export(
                    shown.path,
                    shown.mesh,
                    &options,
                    pathfollow_export::Container::Glb,
                    &mut bytes,
                ) {
                    Ok(_) => {
                        let _ = download("pathfollow.glb", "model/gltf-binary", &bytes);
                    }
                    Err(e) => log::warn(&format!("cannot export: {e}")),
                }
            }
            if ui.button("download samples .csv").clicked() {
                let orienter = Orienter::new(shown.path, shown.method, &Default::default());
                let params = pathfollow_export::samples::Params::PerSegment(
                    pathfollow_core::path::DEFAULT_SAMPLES_PER_SEGMENT,
                );
                let mut csv = Vec::new();
                match pathfollow_export::samples::write_csv(
                    &mut csv,
                    shown.path,
                    &mut orienter.walk(),
                    &Default::default(),
                    &params,
                    &Default::default(),
                    None,
                ) {
                    Ok(()) => {
                        let name = format!("pathfollow-{}.csv", shown.method.name());
                        let _ = download(&name, "text/csv", &csv);
                    }
                    Err(e) => log::warn(&format!("cannot write the samples: {e}")),
                }
            }
        });
    }
}

mod log {
    pub(super) fn warn(message: &str) {
        web_sys::console::warn_1(&message.into());
    }
}

/// The web app: the viewer, and the page's status element kept up to date.
struct WebApp {
    viewer: Viewer,
    report: Arc<Mutex<Report>>,
    shown: String,
    /// The editor's state and the title last written into the page.
    edit_shown: crate::EditState,
    title_shown: String,
    /// The address's `u=`, applied once the fetched scene is there.
    start_u: Option<f64>,
}

impl eframe::App for WebApp {
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        eframe::App::clear_color(&self.viewer, visuals)
    }

    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.viewer.ui(ui, frame);
        // for benchmarks and tests: frames drawn (`window.pathfollowFrames`), milliseconds
        // in each phase of them (`pathfollowPhases`) and the WebAssembly memory
        // (`pathfollowMemory`)
        if let (Some(window), Ok(r)) = (web_sys::window(), self.report.lock()) {
            let set = |name: &str, value: &JsValue| {
                let _ = js_sys::Reflect::set(&window, &JsValue::from_str(name), value);
            };
            set("pathfollowFrames", &JsValue::from_f64(r.frames as f64));
            let phases = js_sys::Object::new();
            for (name, ms) in &r.phases.0 {
                let _ = js_sys::Reflect::set(
                    &phases,
                    &JsValue::from_str(name),
                    &JsValue::from_f64(*ms),
                );
            }
            set("pathfollowPhases", &phases);
            if r.frames == 1 {
                set("pathfollowMemory", &wasm_bindgen::memory());
            }
        }
        if let Some(u) = self.start_u.take() {
            self.viewer.set_u(u);
        }
        if SAVE_ASKED.swap(false, std::sync::atomic::Ordering::SeqCst) {
            self.viewer.request_save();
        }
        DIRTY.store(self.viewer.dirty(), std::sync::atomic::Ordering::SeqCst);
        let (edit, title) = self
            .report
            .lock()
            .map(|r| (r.edit.clone(), r.title.clone()))
            .unwrap_or_default();
        if edit != self.edit_shown {
            set_edit_attributes(&edit);
            self.edit_shown = edit;
        }
        if title != self.title_shown {
            if let Some(d) = web_sys::window().and_then(|w| w.document()) {
                d.set_title(&title);
            }
            self.title_shown = title;
        }
        let status = self
            .report
            .lock()
            .map(|r| r.status.clone())
            .unwrap_or_default();
        if status != self.shown {
            set_status(&status);
            self.shown = status;
        }
    }
}

/// Starts the viewer on the canvas with id `canvas_id`, the scene from the page's address.
///
/// # Errors
///
/// Where the canvas is missing or the graphics cannot start (the status says so too).
pub async fn start(canvas_id: &str) -> Result<(), JsValue> {
    let q = query();
    set_status("loading");
    set_notes(&q.notes);
    let mut options = ViewerOptions {
        closed: q.closed,
        method: q.method.unwrap_or_default(),
        compare: q.compare,
        curve_color: q.curve_color,
        ribbon: q.ribbon,
        no_tilt: q.no_tilt,
        through: q.through,
        no_antialiasing: q.no_antialiasing,
        edit: q.edit,
        keys: q.keys,
        notes: q.notes.clone(),
        fov_deg: q.fov_deg,
        objects: q.objects.unwrap_or(1),
        spacing: q.spacing,
        camera: q
            .camera
            .as_ref()
            .and_then(pathfollow_core::shot::CameraSpec::rig),
        ..ViewerOptions::default()
    };
    let mut failed = Vec::new();
    for (param, url, slot) in [
        ("path", &q.path, &mut options.path),
        ("model", &q.model, &mut options.model),
    ] {
        if let Some(url) = url {
            match fetch(param, url).await {
                Ok(bytes) => *slot = Some(Source::Bytes(bytes)),
                Err(e) => failed.push(e),
            }
        }
    }
    // a camera on a second path: its file from the site, read as a path file is
    if let Some(pathfollow_core::shot::CameraSpec::Path { file, look }) = &q.camera {
        let read = fetch("camera", file).await.and_then(|bytes| {
            let request = pathfollow_io::scene::PathRequest {
                file: Some(&bytes),
                closed: false,
                no_tilt: false,
                through: false,
            };
            pathfollow_io::scene::load_path(&request).map_err(|e| format!("camera={}: {e}", file))
        });
        match read {
            Ok(loaded) => {
                options.camera = Some(pathfollow_core::shot::CameraRig::Path(
                    pathfollow_core::shot::CameraPath::new(
                        &loaded.path,
                        &pathfollow_core::FrameOptions::default(),
                        pathfollow_core::track::Timing::Speed,
                        *look,
                    ),
                ));
            }
            Err(e) => failed.push(e),
        }
    }
    // what the model names (a .gltf's .bin, an OBJ's .mtl), from beside it on the site;
    // one that cannot be had is named when the model loads
    if let (Some(url), Some(Source::Bytes(model))) = (&q.model, &options.model) {
        let folder = url.rsplit_once('/').map_or("", |(folder, _)| folder);
        for name in pathfollow_io::scene::files_named_by(model) {
            let beside = if folder.is_empty() {
                name.clone()
            } else {
                format!("{folder}/{name}")
            };
            if let Ok(mut bytes) = fetch("model", &beside).await {
                bytes.name = name;
                options.companions.push(bytes);
            }
        }
    }
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or("no document")?;
    let canvas: web_sys::HtmlCanvasElement = document
        .get_element_by_id(canvas_id)
        .ok_or("no canvas")?
        .dyn_into()?;
    let report = Arc::new(Mutex::new(Report::default()));
    let app_report = report.clone();
    let start_u = q.u;
    let web_options = eframe::WebOptions::default();
    let result = eframe::WebRunner::new()
        .start(
            canvas,
            web_options,
            Box::new(move |_cc| {
                let mut viewer = Viewer::new(options, app_report.clone());
                wire_file_input(viewer.files_mut().delivery());
                wire_save_and_leave();
                if let Some(e) = failed.first() {
                    viewer.show_error(e.clone());
                }
                Ok(Box::new(WebApp {
                    viewer,
                    report: app_report,
                    shown: String::new(),
                    edit_shown: crate::EditState::default(),
                    title_shown: String::new(),
                    start_u,
                }))
            }),
        )
        .await;
    if let Err(e) = &result {
        set_status(&format!("error: the viewer cannot start: {e:?}"));
    }
    result
}
