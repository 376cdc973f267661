//! The page's analyst: a Web Worker a long path's analysis. The worker (`analysis.js`
//! beside the page) loads this same WebAssembly module, takes the path as numbers
//! ([`crate::analysis::path_numbers`]), runs [`analyse`] and sends the analysis back as
//! numbers, so the page draws while it works; the worker ends with its job, and its memory
//! with it.

use std::cell::RefCell;
use std::rc::Rc;

use pathfollow_core::EveryMethod;
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

use crate::analysis::{Analysis, analyse_numbers, path_numbers};
use crate::platform::{Analysing, Analyst};

/// The worker's script, beside the page.
const SCRIPT: &str = "analysis.js";

/// The analysis of the path that `path` holds as numbers, as numbers (empty for numbers
/// that are not a path): the worker's job.
#[must_use]
pub fn analyse(path: &[f64]) -> Vec<f64> {
    analyse_numbers(path).map_or_else(Vec::new, |a| a.numbers())
}

/// Starts a worker a path.
#[derive(Debug, Default)]
pub(crate) struct Workers;

type Slot = Rc<RefCell<Option<Result<Analysis, String>>>>;

impl Analyst for Workers {
    fn start(&mut self, methods: &EveryMethod) -> Box<dyn Analysing> {
        let slot: Slot = Rc::default();
        let options = web_sys::WorkerOptions::new();
        options.set_type(web_sys::WorkerType::Module);
        let worker = match web_sys::Worker::new_with_options(SCRIPT, &options) {
            Ok(w) => w,
            Err(e) => {
                let why = e
                    .as_string()
                    .unwrap_or_else(|| "the browser refused".into());
                *slot.borrow_mut() = Some(Err(format!("cannot start the analysis: {why}")));
                return Box::new(Job {
                    worker: None,
                    slot,
                    _handlers: None,
                });
            }
        };
        let on_message = Closure::<dyn FnMut(web_sys::MessageEvent)>::new({
            let slot = slot.clone();
            move |event: web_sys::MessageEvent| {
                let numbers = js_sys::Float64Array::new(&event.data()).to_vec();
                *slot.borrow_mut() = Some(
                    Analysis::from_numbers(&numbers)
                        .ok_or_else(|| "the analysis came back unreadable".to_owned()),
                );
            }
        });
        let on_error = Closure::<dyn FnMut(web_sys::ErrorEvent)>::new({
            let slot = slot.clone();
            move |event: web_sys::ErrorEvent| {
                *slot.borrow_mut() = Some(Err(format!("the analysis failed: {}", event.message())));
            }
        });
        worker.set_onmessage(Some(on_message.as_ref().unchecked_ref()));
        worker.set_onerror(Some(on_error.as_ref().unchecked_ref()));
        let input = js_sys::Float64Array::from(&path_numbers(methods.path())[..]);
        if let Err(e) =
            worker.post_message_with_transfer(&input, &js_sys::Array::of1(&input.buffer()))
        {
            let why = e.as_string().unwrap_or_default();
            *slot.borrow_mut() = Some(Err(format!("cannot send the path to the analysis: {why}")));
        }
        Box::new(Job {
            worker: Some(worker),
            slot,
            _handlers: Some((on_message, on_error)),
        })
    }
}

/// One path's analysis in its worker.
struct Job {
    worker: Option<web_sys::Worker>,
    slot: Slot,
    /// The worker's handlers, kept while it may call them.
    #[allow(clippy::type_complexity)]
    _handlers: Option<(
        Closure<dyn FnMut(web_sys::MessageEvent)>,
        Closure<dyn FnMut(web_sys::ErrorEvent)>,
    )>,
}

impl Analysing for Job {
    fn take(&mut self) -> Option<Result<Analysis, String>> {
        let done = self.slot.borrow_mut().take()?;
        if let Some(w) = self.worker.take() {
            w.terminate();
        }
        Some(done)
    }
}

impl Drop for Job {
    /// A job no longer wanted (a newer load or edit) stops its worker.
    fn drop(&mut self) {
        if let Some(w) = self.worker.take() {
            w.terminate();
        }
    }
}
