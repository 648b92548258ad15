//! The controller against the closed forms of the paper, in closed loop with
//! the droop plant.

mod closed_loop;
