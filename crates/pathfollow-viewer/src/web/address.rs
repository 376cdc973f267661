//! The page's address: its parameters read once into a [`Query`] (what cannot be taken
//! becomes a note), and files fetched by address from the same site, failures in words.

use pathfollow_core::compare::Measure;
use pathfollow_core::frames::Method;
use pathfollow_io::scene::NamedBytes;
use wasm_bindgen::JsCast;

/// The page's address parameters.
#[derive(Debug, Clone, Default, PartialEq)]
pub(super) struct Query {
    pub(super) path: Option<String>,
    pub(super) model: Option<String>,
    pub(super) closed: bool,
    pub(super) method: Option<Method>,
    pub(super) compare: bool,
    pub(super) u: Option<f64>,
    pub(super) curve_color: Option<Measure>,
    /// `ribbon=1`: start with the ribbon.
    pub(super) ribbon: bool,
    /// `tilt=0`: ignore the file's tilts.
    pub(super) no_tilt: bool,
    /// `through=1`: the file's points are points the curve passes through.
    pub(super) through: bool,
    /// `aa=0`: start without antialiasing.
    pub(super) no_antialiasing: bool,
    /// `edit=1`: start in edit mode.
    pub(super) edit: bool,
    /// `keys=K&way=W`: start with the object at interpolated keys.
    pub(super) keys: Option<(usize, pathfollow_core::keys::Interpolation)>,
    /// `camera=`: start with this camera (a `path:` one's file fetched from the site).
    pub(super) camera: Option<pathfollow_core::shot::CameraSpec>,
    /// `fov=DEG`: its vertical field of view.
    pub(super) fov_deg: Option<f64>,
    /// `objects=N`: a train of N copies of the object.
    pub(super) objects: Option<u32>,
    /// `spacing=D`: their spacing along the arc, path units.
    pub(super) spacing: Option<f64>,
    /// What was wrong with the parameters, one line each (the page goes on without them).
    pub(super) notes: Vec<String>,
}

pub(super) fn query() -> Query {
    use pathfollow_core::keys::Interpolation;
    let Some(search) = web_sys::window().and_then(|w| w.location().search().ok()) else {
        return Query::default();
    };
    let Ok(params) = web_sys::UrlSearchParams::new_with_str(&search) else {
        return Query::default();
    };
    let get = |k: &str| params.get(k).filter(|v| !v.is_empty());
    let yes = |k: &str| get(k).is_some_and(|v| v == "1" || v == "true");
    let mut notes = Vec::new();
    // a parameter read by `read`, or a note saying what it takes and what the page does
    let mut take = |name: &str, read: &dyn Fn(&str) -> Option<()>, takes: String| {
        let value = get(name)?;
        if read(&value).is_none() {
            notes.push(format!("{name}={value}: {takes}"));
            return None;
        }
        Some(value)
    };
    let names = |names: &[&str]| names.join(", ");
    let method_names: Vec<&str> = Method::ALL.iter().map(|m| m.name()).collect();
    let method = take(
        "method",
        &|v| v.parse::<Method>().ok().map(drop),
        format!("not a method ({}); showing rmf", names(&method_names)),
    )
    .and_then(|v| v.parse().ok());
    let number = |v: &str| v.parse::<f64>().ok().filter(|u| u.is_finite());
    let u = take(
        "u",
        &|v| number(v).map(drop),
        "not a number (u runs from 0 to the number of segments); starting at 0".into(),
    )
    .and_then(|v| number(&v));
    let mut measure_names = vec!["none"];
    measure_names.extend(Measure::ALL.iter().map(|m| m.name()));
    let curve_color = take(
        "curve",
        &|v| (v == "none" || v.parse::<Measure>().is_ok()).then_some(()),
        format!(
            "not a curve colour ({}); the curve is plain",
            names(&measure_names)
        ),
    )
    .and_then(|v| v.parse().ok());
    let keys_per_segment = |v: &str| v.parse::<usize>().ok().filter(|k| (1..=16).contains(k));
    let keys = take(
        "keys",
        &|v| keys_per_segment(v).map(drop),
        "not a number of keys a segment from 1 to 16; no keys".into(),
    )
    .and_then(|v| keys_per_segment(&v));
    let way_of = |v: &str| Interpolation::ALL.into_iter().find(|i| i.name() == v);
    let way_names: Vec<&str> = Interpolation::ALL.iter().map(|w| w.name()).collect();
    let way = take(
        "way",
        &|v| way_of(v).map(drop),
        format!("not a way ({}); slerp", names(&way_names)),
    )
    .and_then(|v| way_of(&v));
    let camera = take(
        "camera",
        &|v| {
            v.parse::<pathfollow_core::shot::CameraSpec>()
                .ok()
                .map(drop)
        },
        format!(
            "not a camera ({}); the orbit camera",
            pathfollow_core::shot::CameraSpec::TAKES
        ),
    )
    .and_then(|v| v.parse().ok());
    let fov = |v: &str| number(v).filter(|d| *d > 0.0 && *d < 180.0);
    let fov_deg = take(
        "fov",
        &|v| fov(v).map(drop),
        "not a field of view (degrees above 0 and below 180); 50".into(),
    )
    .and_then(|v| fov(&v));
    let count = |v: &str| v.parse::<u32>().ok().filter(|n| (1..=10_000).contains(n));
    let objects = take(
        "objects",
        &|v| count(v).map(drop),
        "not a number of objects from 1 to 10000; one object".into(),
    )
    .and_then(|v| count(&v));
    let distance = |v: &str| number(v).filter(|d| *d > 0.0);
    let spacing = take(
        "spacing",
        &|v| distance(v).map(drop),
        "not a spacing (path units above 0); the model's length plus a tenth".into(),
    )
    .and_then(|v| distance(&v));
    Query {
        camera,
        fov_deg,
        objects,
        spacing,
        path: get("path"),
        model: get("model"),
        closed: yes("closed"),
        method,
        compare: yes("compare"),
        u,
        curve_color,
        ribbon: yes("ribbon"),
        no_tilt: get("tilt").is_some_and(|v| v == "0"),
        through: yes("through"),
        no_antialiasing: get("aa").is_some_and(|v| v == "0"),
        edit: yes("edit"),
        keys: keys.map(|k| (k, way.unwrap_or(Interpolation::Slerp))),
        notes,
    }
}

/// Fetches `url` (relative to the page) as bytes, named by the address as given; what went
/// wrong in one plain line (`param` names the address parameter that gave it). An address
/// on another site is refused before it is fetched: the browser would not give its bytes.
pub(super) async fn fetch(param: &str, url: &str) -> Result<NamedBytes, String> {
    let window = web_sys::window().ok_or("no window")?;
    let location = window.location();
    if let (Ok(here), Ok(origin)) = (location.href(), location.origin())
        && let Ok(address) = web_sys::Url::new_with_base(url, &here)
        && address.origin() != origin
    {
        return Err(format!(
            "{param}={url}: only files of this site can be opened by address; choose the file or drop it on the page"
        ));
    }
    let failed = || {
        format!("cannot fetch {url}: the request failed (offline, or the site does not allow it)")
    };
    let response = wasm_bindgen_futures::JsFuture::from(window.fetch_with_str(url))
        .await
        .map_err(|_| failed())?;
    let response: web_sys::Response = response.dyn_into().map_err(|_| failed())?;
    if !response.ok() {
        let status = response.status();
        let meaning = match status {
            404 | 410 => "not on this site",
            401 | 403 => "the site does not allow it",
            500..=599 => "the site failed to answer",
            _ => "the site refused it",
        };
        return Err(format!("cannot fetch {url}: HTTP {status}: {meaning}"));
    }
    let broke_off = || format!("cannot fetch {url}: the download broke off");
    let buffer =
        wasm_bindgen_futures::JsFuture::from(response.array_buffer().map_err(|_| broke_off())?)
            .await
            .map_err(|_| broke_off())?;
    Ok(NamedBytes {
        name: url.to_owned(),
        bytes: js_sys::Uint8Array::new(&buffer).to_vec(),
    })
}
