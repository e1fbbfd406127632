//! Vehicle files (`vehicles/*.json`, the CLI's `--vehicle`) feed every limit the planner uses,
//! so `Vehicle::from_json` must reject any value that would make a limit non-finite or negative
//! (as a `VehicleError` naming the field) and never panic; an accepted vehicle's tyre and engine
//! limits are checked finite over a range of speeds.
//! Body: `overtake::fuzz_entry::vehicle_json`.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = overtake::fuzz_entry::vehicle_json(data);
});
