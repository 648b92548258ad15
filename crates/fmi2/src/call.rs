//! The fmi2 functions as data: each [`Call`] knows its C name, the
//! interface that declares it, and the [`State`]s in which an instance
//! may receive it. The export layer's state machine, the checker's list of
//! required symbols, the importer's required functions and the crash
//! guard's flight recorder all read this one table.

use serde::{Deserialize, Serialize};

/// fmi2Status, in the standard's numbering.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    Pending = 5,
}

impl Status {
    pub fn from_code(code: i64) -> Option<Status> {
        Some(match code {
            0 => Status::Ok,
            1 => Status::Warning,
            2 => Status::Discard,
            3 => Status::Error,
            4 => Status::Fatal,
            5 => Status::Pending,
            _ => return None,
        })
    }

    /// `fmi2OK`, `fmi2Error`, ...
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "fmi2OK",
            Status::Warning => "fmi2Warning",
            Status::Discard => "fmi2Discard",
            Status::Error => "fmi2Error",
            Status::Fatal => "fmi2Fatal",
            Status::Pending => "fmi2Pending",
        }
    }

    /// OK or Warning: the call did what was asked.
    pub fn succeeded(self) -> bool {
        matches!(self, Status::Ok | Status::Warning)
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Which part of the standard declares a function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Interface {
    /// Section 2.1: every FMU exports it.
    Common,
    /// Section 3.2: exported when `<ModelExchange>` is declared.
    ModelExchange,
    /// Section 4.2: exported when `<CoSimulation>` is declared.
    CoSimulation,
}

impl Interface {
    /// The section that declares the interface's functions, as a rule name.
    pub fn rule(self) -> &'static str {
        match self {
            Interface::Common => "FMI2 2.1",
            Interface::ModelExchange => "FMI2 3.2",
            Interface::CoSimulation => "FMI2 4.2",
        }
    }
}

/// The states of an FMU instance: those of the co-simulation state machine
/// (section 4.2.4) and of the model-exchange state machine (section 3.2.3).
/// An instance is of one interface, so it only ever reaches its own
/// machine's states and the shared ones.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum State {
    Instantiated,
    InitializationMode,
    /// Co-simulation.
    StepComplete,
    /// Co-simulation, asynchronous stepping only.
    StepInProgress,
    StepFailed,
    /// Co-simulation, asynchronous stepping only.
    StepCanceled,
    /// Model exchange.
    EventMode,
    /// Model exchange.
    ContinuousTimeMode,
    Terminated,
    Error,
    Fatal,
}

impl State {
    /// The states a synchronous co-simulation slave can be in.
    pub const CO_SIMULATION: [State; 7] = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::StepFailed,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];

    /// The states of a model-exchange instance.
    pub const MODEL_EXCHANGE: [State; 7] = [
        State::Instantiated,
        State::InitializationMode,
        State::EventMode,
        State::ContinuousTimeMode,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];
}

macro_rules! calls {
    ($($variant:ident = $name:literal, $interface:ident;)*) => {
        /// An fmi2 function of `fmi2Functions.h`.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
        pub enum Call {
            $($variant,)*
        }

        impl Call {
            /// Every function, in the order of `fmi2Functions.h`.
            pub const ALL: &'static [Call] = &[$(Call::$variant,)*];

            /// The C name, `fmi2DoStep`.
            pub const fn name(self) -> &'static str {
                match self {
                    $(Call::$variant => $name,)*
                }
            }

            pub const fn interface(self) -> Interface {
                match self {
                    $(Call::$variant => Interface::$interface,)*
                }
            }
        }
    };
}

calls! {
    GetTypesPlatform = "fmi2GetTypesPlatform", Common;
    GetVersion = "fmi2GetVersion", Common;
    SetDebugLogging = "fmi2SetDebugLogging", Common;
    Instantiate = "fmi2Instantiate", Common;
    FreeInstance = "fmi2FreeInstance", Common;
    SetupExperiment = "fmi2SetupExperiment", Common;
    EnterInitializationMode = "fmi2EnterInitializationMode", Common;
    ExitInitializationMode = "fmi2ExitInitializationMode", Common;
    Terminate = "fmi2Terminate", Common;
    Reset = "fmi2Reset", Common;
    GetReal = "fmi2GetReal", Common;
    GetInteger = "fmi2GetInteger", Common;
    GetBoolean = "fmi2GetBoolean", Common;
    GetString = "fmi2GetString", Common;
    SetReal = "fmi2SetReal", Common;
    SetInteger = "fmi2SetInteger", Common;
    SetBoolean = "fmi2SetBoolean", Common;
    SetString = "fmi2SetString", Common;
    GetFMUstate = "fmi2GetFMUstate", Common;
    SetFMUstate = "fmi2SetFMUstate", Common;
    FreeFMUstate = "fmi2FreeFMUstate", Common;
    SerializedFMUstateSize = "fmi2SerializedFMUstateSize", Common;
    SerializeFMUstate = "fmi2SerializeFMUstate", Common;
    DeSerializeFMUstate = "fmi2DeSerializeFMUstate", Common;
    GetDirectionalDerivative = "fmi2GetDirectionalDerivative", Common;
    EnterEventMode = "fmi2EnterEventMode", ModelExchange;
    NewDiscreteStates = "fmi2NewDiscreteStates", ModelExchange;
    EnterContinuousTimeMode = "fmi2EnterContinuousTimeMode", ModelExchange;
    CompletedIntegratorStep = "fmi2CompletedIntegratorStep", ModelExchange;
    SetTime = "fmi2SetTime", ModelExchange;
    SetContinuousStates = "fmi2SetContinuousStates", ModelExchange;
    GetDerivatives = "fmi2GetDerivatives", ModelExchange;
    GetEventIndicators = "fmi2GetEventIndicators", ModelExchange;
    GetContinuousStates = "fmi2GetContinuousStates", ModelExchange;
    GetNominalsOfContinuousStates = "fmi2GetNominalsOfContinuousStates", ModelExchange;
    SetRealInputDerivatives = "fmi2SetRealInputDerivatives", CoSimulation;
    GetRealOutputDerivatives = "fmi2GetRealOutputDerivatives", CoSimulation;
    DoStep = "fmi2DoStep", CoSimulation;
    CancelStep = "fmi2CancelStep", CoSimulation;
    GetStatus = "fmi2GetStatus", CoSimulation;
    GetRealStatus = "fmi2GetRealStatus", CoSimulation;
    GetIntegerStatus = "fmi2GetIntegerStatus", CoSimulation;
    GetBooleanStatus = "fmi2GetBooleanStatus", CoSimulation;
    GetStringStatus = "fmi2GetStringStatus", CoSimulation;
}

use State::*;

impl Call {
    #[cfg(test)]
    fn from_name(name: &str) -> Option<Call> {
        Call::ALL.iter().copied().find(|c| c.name() == name)
    }

    /// The index of this call in [`Call::ALL`] (a small integer for
    /// records that must be written without allocating).
    pub fn index(self) -> usize {
        self as usize
    }

    /// Does an FMU that declares these interfaces have to export it?
    pub fn required(self, model_exchange: bool, co_simulation: bool) -> bool {
        match self.interface() {
            Interface::Common => true,
            Interface::ModelExchange => model_exchange,
            Interface::CoSimulation => co_simulation,
        }
    }

    /// The states in which an instance may receive this call (the tables
    /// of FMI 2.0 sections 3.2.3 and 4.2.4; a state of the other
    /// interface's machine is never reached, so one list serves both).
    /// fmi2GetTypesPlatform and fmi2GetVersion take no instance and
    /// fmi2Instantiate creates one: their lists are empty.
    pub fn allowed_states(self) -> &'static [State] {
        const ANY_LIVE: &[State] = &[
            Instantiated,
            InitializationMode,
            StepComplete,
            StepFailed,
            EventMode,
            ContinuousTimeMode,
            Terminated,
            Error,
        ];
        const AFTER_INIT_ENTERED: &[State] =
            &[InitializationMode, StepComplete, StepFailed, EventMode, ContinuousTimeMode, Terminated, Error];
        match self {
            Call::GetTypesPlatform | Call::GetVersion | Call::Instantiate => &[],
            Call::SetDebugLogging | Call::Reset | Call::FreeInstance => ANY_LIVE,
            Call::GetFMUstate
            | Call::SetFMUstate
            | Call::FreeFMUstate
            | Call::SerializedFMUstateSize
            | Call::SerializeFMUstate
            | Call::DeSerializeFMUstate => ANY_LIVE,
            Call::SetupExperiment | Call::EnterInitializationMode => &[Instantiated],
            Call::ExitInitializationMode => &[InitializationMode],
            Call::Terminate => &[StepComplete, StepFailed, EventMode, ContinuousTimeMode],
            Call::GetReal | Call::GetInteger | Call::GetBoolean | Call::GetString => AFTER_INIT_ENTERED,
            // In Continuous-Time Mode only continuous Real inputs may be set
            // (section 3.2.3); the value rules say which variable.
            Call::SetReal => &[Instantiated, InitializationMode, StepComplete, EventMode, ContinuousTimeMode],
            Call::SetInteger | Call::SetBoolean | Call::SetString => {
                &[Instantiated, InitializationMode, StepComplete, EventMode]
            }
            Call::GetDirectionalDerivative => AFTER_INIT_ENTERED,
            Call::EnterEventMode => &[EventMode, ContinuousTimeMode],
            Call::NewDiscreteStates | Call::EnterContinuousTimeMode => &[EventMode],
            Call::CompletedIntegratorStep | Call::SetContinuousStates => &[ContinuousTimeMode],
            Call::SetTime => &[EventMode, ContinuousTimeMode],
            Call::GetEventIndicators | Call::GetContinuousStates => {
                &[InitializationMode, EventMode, ContinuousTimeMode, Terminated, Error]
            }
            Call::GetDerivatives => &[EventMode, ContinuousTimeMode, Terminated, Error],
            Call::GetNominalsOfContinuousStates => &[Instantiated, EventMode, ContinuousTimeMode, Terminated, Error],
            Call::SetRealInputDerivatives => &[Instantiated, InitializationMode, StepComplete],
            Call::GetRealOutputDerivatives => &[StepComplete, StepFailed, Terminated, Error],
            Call::DoStep => &[StepComplete],
            // Only while an asynchronous step is pending.
            Call::CancelStep => &[StepInProgress],
            // Not in Error: the status functions report on a step, and after
            // fmi2Error there is none to report on (as in the Reference FMUs).
            Call::GetStatus
            | Call::GetRealStatus
            | Call::GetIntegerStatus
            | Call::GetBooleanStatus
            | Call::GetStringStatus => &[StepComplete, StepFailed, Terminated],
        }
    }

    pub fn allowed_in(self, state: State) -> bool {
        self.allowed_states().contains(&state)
    }
}

impl std::fmt::Display for Call {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_function_once_with_its_name() {
        assert_eq!(Call::ALL.len(), 44);
        for (k, c) in Call::ALL.iter().enumerate() {
            assert_eq!(c.index(), k);
            assert_eq!(Call::from_name(c.name()), Some(*c));
            assert!(c.name().starts_with("fmi2"));
        }
        let me = Call::ALL.iter().filter(|c| c.interface() == Interface::ModelExchange).count();
        let cs = Call::ALL.iter().filter(|c| c.interface() == Interface::CoSimulation).count();
        assert_eq!((me, cs), (10, 9));
    }

    #[test]
    fn machines_keep_to_their_own_states() {
        for c in Call::ALL {
            let me_only = c.interface() == Interface::ModelExchange;
            let cs_only = c.interface() == Interface::CoSimulation;
            for s in c.allowed_states() {
                if me_only {
                    assert!(State::MODEL_EXCHANGE.contains(s), "{c} in {s:?}");
                }
                if cs_only {
                    assert!(State::CO_SIMULATION.contains(s) || *s == StepInProgress, "{c} in {s:?}");
                }
                assert_ne!(*s, Fatal, "{c}: nothing is allowed after fmi2Fatal");
            }
        }
    }
}
