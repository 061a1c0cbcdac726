//! What the page holds, behind the one handle of the bindings: a [`session::Session`] per
//! dataset (its files, training, views, lessons, live sensor, exports), the
//! [`workbench::Workbench`] of datasets, and the lessons' numbers ([`lessons`]). Built on
//! the soft sensor (`sensor`) and `deploy`; nothing below imports it.

pub mod lessons;
pub mod session;
pub mod typescript;
pub mod workbench;
