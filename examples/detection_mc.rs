//! Monte Carlo of the attack detector (src/detection_mc.rs): prints the
//! tables of docs/detection.md.
//!
//!     cargo run --release --example detection_mc -- --runs 1000
//!
//! Options: --runs N (1000), --horizon S (20), --threads N (2), --seed N (1),
//! --evasion N (60 pairs), --sensor-noise X (0.05 rad/s), --channel-noise X
//! (0.02 rad/s), --csv FILE (one line per run).

use mgfmu::detection_mc::{self, Config};
use std::time::Instant;

fn main() {
    let mut c = Config::default();
    let mut csv: Option<String> = None;
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mut i = 0;
    while i < args.len() {
        let val = |k: usize| -> &str {
            args.get(k + 1).map(String::as_str).unwrap_or_else(|| {
                eprintln!("{} needs a value", args[k]);
                std::process::exit(2)
            })
        };
        let num = |k: usize| -> f64 {
            val(k).parse().unwrap_or_else(|_| {
                eprintln!("{}: `{}` is not a number", args[k], val(k));
                std::process::exit(2)
            })
        };
        match args[i].as_str() {
            "--runs" => c.runs = num(i) as usize,
            "--horizon" => c.horizon = num(i),
            "--threads" => c.threads = num(i) as usize,
            "--seed" => c.seed = num(i) as u64,
            "--evasion" => c.evasion_runs = num(i) as usize,
            "--sensor-noise" => {
                c.sensor_noise_omega = num(i);
                c.sensor_noise_mp_p = num(i);
            }
            "--channel-noise" => c.channel_noise = num(i),
            "--csv" => csv = Some(val(i).to_string()),
            other => {
                eprintln!("unknown option {other}");
                std::process::exit(2)
            }
        }
        i += 2;
    }
    let system = mgfmu::system::System::reference();
    let specs = detection_mc::specs(&system, &c);
    let start = Instant::now();
    let results = match detection_mc::run_all(&system, &c, &specs) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(1)
        }
    };
    let wall = start.elapsed().as_secs_f64();
    print!("{}", detection_mc::report(&results, &c));
    let sim: f64 = specs.len() as f64 * c.horizon;
    println!("{} runs ({} s simulated) in {wall:.1} s wall on {} threads ({:.0} simulated s per wall s)", specs.len(), sim, c.threads, sim / wall);
    if let Some(path) = csv {
        let mut text = String::from("index,experiment,kind,signal,receiver,sender,ratio,onset,t_detect,latency_ms,false_alarms,peak_corruption,sustained_corruption,freq_dev_end,loads\n");
        for r in &results {
            let a = r.spec.attack.as_ref();
            text.push_str(&format!(
                "{},{:?},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                r.spec.index,
                r.spec.experiment,
                a.map(|a| a.kind.name()).unwrap_or("none"),
                a.map(|a| format!("{:?}", a.signal)).unwrap_or_default(),
                a.map(|a| a.receiver_sender.0.to_string()).unwrap_or_default(),
                a.map(|a| a.receiver_sender.1.to_string()).unwrap_or_default(),
                a.map(|a| a.ratio.to_string()).unwrap_or_default(),
                a.map(|a| a.onset.to_string()).unwrap_or_default(),
                r.t_detect.map(|t| t.to_string()).unwrap_or_default(),
                r.t_detect.zip(a).map(|(t, a)| ((t - a.onset) * 1e3).to_string()).unwrap_or_default(),
                r.false_alarms,
                r.peak_corruption,
                r.sustained_corruption,
                r.freq_dev_end,
                r.spec.loads.len()
            ));
        }
        if let Err(e) = std::fs::write(&path, text) {
            eprintln!("cannot write {path}: {e}");
            std::process::exit(1)
        }
        println!("wrote {path}");
    }
}
