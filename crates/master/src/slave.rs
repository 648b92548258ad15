//! The seam between an execution and what it steps (libcosim's `slave`):
//! [`Slave`] is implemented by an imported FMU ([`FmuSlave`], through its
//! binary) and by a model in this process ([`InProcessSlave`], through the
//! export layer's `Instance`, so an in-process run obeys exactly the rules
//! an FMU obeys: the state machine, bounds, `parameters_changed`).

use mgfmu_export::Logger;
use mgfmu_fmi2::md::ScalarVariable;
use mgfmu_fmi2::{BaseType, Call, Status};
use mgfmu_import::{CallError, CallRecorder, Instance};
use std::sync::{Arc, Mutex};

/// One message a slave's model logged.
#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    pub(crate) instance: String,
    /// The fmi2Status the message came with.
    pub(crate) status: Status,
    pub(crate) message: String,
}

impl Message {
    /// Errors and warnings (fmi2Warning, fmi2Discard, fmi2Error, fmi2Fatal).
    pub fn is_problem(&self) -> bool {
        self.status != Status::Ok
    }
}

impl std::fmt::Display for Message {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let level = match self.status {
            Status::Ok | Status::Pending => "info",
            Status::Warning | Status::Discard => "warning",
            Status::Error | Status::Fatal => "error",
        };
        write!(f, "[{}] {level}: {}", self.instance, self.message)
    }
}

/// What an execution needs of a simulator. Value references and types are
/// those of the component's model description.
pub(crate) trait Slave: Send {
    fn name(&self) -> &str;
    fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), CallError>;
    fn enter_initialization_mode(&mut self) -> Result<(), CallError>;
    fn exit_initialization_mode(&mut self) -> Result<(), CallError>;
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), CallError>;
    fn terminate(&mut self) -> Result<(), CallError>;
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), CallError>;
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), CallError>;
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), CallError>;
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), CallError>;
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), CallError>;
    fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), CallError>;
    /// After fmi2Error or fmi2Fatal: no fmi2Terminate.
    fn has_failed(&self) -> bool;
    /// The messages logged since the last call of this.
    fn take_messages(&mut self) -> Vec<Message>;

    /// Set one variable of any numeric type from an f64 (Booleans: 0/1).
    fn set_value(&mut self, var: &ScalarVariable, value: f64) -> Result<(), CallError> {
        let vr = var.value_reference;
        match var.base_type() {
            Some(BaseType::Real) => self.set_real(&[vr], &[value]),
            Some(BaseType::Integer | BaseType::Enumeration) => self.set_integer(&[vr], &[value as i32]),
            Some(BaseType::Boolean) => self.set_boolean(&[vr], &[i32::from(value != 0.0)]),
            _ => Err(CallError {
                instance: self.name().to_string(),
                call: Call::SetString.name(),
                time: 0.0,
                status: "not called".into(),
                detail: vec![format!("`{}` is a String; the master sets numbers only", var.name)],
            }),
        }
    }
}

/// An imported FMU instance.
pub(crate) struct FmuSlave {
    instance: Instance,
}

impl FmuSlave {
    pub(crate) fn new(instance: Instance) -> FmuSlave {
        FmuSlave { instance }
    }
}

impl Slave for FmuSlave {
    fn name(&self) -> &str {
        self.instance.name()
    }
    fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), CallError> {
        self.instance.setup_experiment(None, start, stop)
    }
    fn enter_initialization_mode(&mut self) -> Result<(), CallError> {
        self.instance.enter_initialization_mode()
    }
    fn exit_initialization_mode(&mut self) -> Result<(), CallError> {
        self.instance.exit_initialization_mode()
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), CallError> {
        self.instance.do_step(t, h)
    }
    fn terminate(&mut self) -> Result<(), CallError> {
        self.instance.terminate()
    }
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), CallError> {
        self.instance.get_real(vrs, out)
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), CallError> {
        self.instance.set_real(vrs, values)
    }
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), CallError> {
        self.instance.get_integer(vrs, out)
    }
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), CallError> {
        self.instance.set_integer(vrs, values)
    }
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), CallError> {
        self.instance.get_boolean(vrs, out)
    }
    fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), CallError> {
        self.instance.set_boolean(vrs, values)
    }
    fn has_failed(&self) -> bool {
        self.instance.has_failed()
    }
    fn take_messages(&mut self) -> Vec<Message> {
        let records = self.instance.take_records();
        if records.is_empty() {
            // Every step asks: no allocation for the usual nothing.
            return Vec::new();
        }
        let name = self.instance.name().to_string();
        records
            .into_iter()
            .map(|r| Message {
                // The FMU names itself in the record; one that passes NULL or
                // another name is still shown under the instance the master made.
                instance: name.clone(),
                status: Status::from_code(i64::from(r.status)).unwrap_or(Status::Error),
                message: r.message,
            })
            .collect()
    }
}

type Inbox = Arc<Mutex<Vec<(Status, String)>>>;

/// A model in this process behind the export layer's `Instance`.
pub(crate) struct InProcessSlave {
    instance: mgfmu_export::Instance,
    inbox: Inbox,
    time: f64,
    failed: bool,
    recorder: Option<(Arc<CallRecorder>, usize)>,
}

/// The logger an in-process instance writes to: messages wait in the inbox
/// until the execution takes them.
pub(crate) fn in_process_logger(name: &str, logging_on: bool) -> (Logger, Inbox) {
    let inbox: Inbox = Arc::default();
    let sink = Arc::clone(&inbox);
    let logger = Logger::rust(
        name,
        Box::new(move |status, _category, message| {
            sink.lock().unwrap_or_else(|p| p.into_inner()).push((status, message.to_string()))
        }),
        logging_on,
    );
    (logger, inbox)
}

impl InProcessSlave {
    pub(crate) fn new(
        instance: mgfmu_export::Instance,
        inbox: Inbox,
        recorder: Option<Arc<CallRecorder>>,
    ) -> InProcessSlave {
        let recorder = recorder.map(|r| {
            let idx = r.register(&instance.name);
            (r, idx)
        });
        InProcessSlave { instance, inbox, time: 0.0, failed: false, recorder }
    }

    fn run(&mut self, call: Call, f: impl FnOnce(&mut mgfmu_export::Instance) -> Status) -> Result<(), CallError> {
        if let Some((r, idx)) = &self.recorder {
            r.enter(*idx, call, self.time);
        }
        let status = f(&mut self.instance);
        if let Some((r, _)) = &self.recorder {
            r.leave();
        }
        if status.succeeded() {
            return Ok(());
        }
        if matches!(status, Status::Error | Status::Fatal) {
            self.failed = true;
        }
        let detail = self
            .inbox
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .iter()
            .filter(|(s, _)| *s != Status::Ok)
            .map(|(_, m)| m.clone())
            .collect();
        Err(CallError {
            instance: self.instance.name.clone(),
            call: call.name(),
            time: self.time,
            status: status.name().into(),
            detail,
        })
    }
}

impl Slave for InProcessSlave {
    fn name(&self) -> &str {
        &self.instance.name
    }
    fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Result<(), CallError> {
        self.time = start;
        self.run(Call::SetupExperiment, |i| i.setup_experiment(None, start, stop))
    }
    fn enter_initialization_mode(&mut self) -> Result<(), CallError> {
        self.run(Call::EnterInitializationMode, |i| i.enter_initialization_mode())
    }
    fn exit_initialization_mode(&mut self) -> Result<(), CallError> {
        self.run(Call::ExitInitializationMode, |i| i.exit_initialization_mode())
    }
    fn do_step(&mut self, t: f64, h: f64) -> Result<(), CallError> {
        self.time = t;
        self.run(Call::DoStep, |i| i.do_step(t, h))?;
        self.time = t + h;
        Ok(())
    }
    fn terminate(&mut self) -> Result<(), CallError> {
        self.run(Call::Terminate, |i| i.terminate())
    }
    fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), CallError> {
        self.run(Call::GetReal, |i| i.get(vrs, out))
    }
    fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), CallError> {
        self.run(Call::SetReal, |i| i.set(vrs, values))
    }
    fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), CallError> {
        self.run(Call::GetInteger, |i| i.get(vrs, out))
    }
    fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), CallError> {
        self.run(Call::SetInteger, |i| i.set(vrs, values))
    }
    fn get_boolean(&mut self, vrs: &[u32], out: &mut [i32]) -> Result<(), CallError> {
        self.run(Call::GetBoolean, |i| i.get(vrs, mgfmu_export::CBool::slice_mut(out)))
    }
    fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> Result<(), CallError> {
        self.run(Call::SetBoolean, |i| i.set(vrs, mgfmu_export::CBool::slice(values)))
    }
    fn has_failed(&self) -> bool {
        self.failed
    }
    fn take_messages(&mut self) -> Vec<Message> {
        let mut inbox = self.inbox.lock().unwrap_or_else(|p| p.into_inner());
        if inbox.is_empty() {
            // Every step asks; almost always there is nothing to hand over.
            return Vec::new();
        }
        let name = &self.instance.name;
        std::mem::take(&mut *inbox)
            .into_iter()
            .map(|(status, message)| Message { instance: name.clone(), status, message })
            .collect()
    }
}
