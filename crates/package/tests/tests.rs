//! What mgfmu export writes: the checked-in model descriptions, and FMUs that
//! fmpy validates and simulates.

mod fmpy;
mod model_description;
mod platforms;
