//! Corel Painter script export and replay (under construction).
