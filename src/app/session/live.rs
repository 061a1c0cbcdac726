//! The model stepped one sample at a time on the page's simulated robot.

use super::*;

impl Session {
    /// Starts estimating live from rows whose values are named by `columns` (the
    /// simulator's canonical header), from a zero reservoir state.
    pub fn live_start(&mut self, columns: &[String]) -> Result<()> {
        self.live = Some(LiveSensor::new(self.sensor()?, columns)?.with_baselines(&self.baselines));
        Ok(())
    }

    /// The baselines' estimates of the targets at the last live step, original units, from
    /// the same (faulted) inputs as the ESN's.
    pub fn live_baselines(&self) -> Result<Vec<(BaselineKind, Vec<f64>)>> {
        let live = self
            .live
            .as_ref()
            .ok_or_else(|| Error::NotReady("start the live robot after training".into()))?;
        Ok(live
            .baseline_estimates()
            .into_iter()
            .map(|(k, v)| (k, v.to_vec()))
            .collect())
    }

    /// What the last live sample's estimate is worth: its flags and each target's contact.
    pub fn live_status(&self) -> Result<LiveStatus> {
        let live = self
            .live
            .as_ref()
            .ok_or_else(|| Error::NotReady("start the live robot after training".into()))?;
        let sensor = self.sensor()?;
        let flags = live.flags();
        Ok(LiveStatus {
            warmup: flags & crate::sensor::shift::FLAG_WARMUP != 0,
            out_of_range: flags & crate::sensor::shift::FLAG_OUT_OF_RANGE != 0,
            contact: (sensor.contact.iter().zip(live.contact()))
                .map(|(t, &c)| t.map(|_| c))
                .collect(),
            measured_above: sensor
                .contact
                .iter()
                .map(|t| t.map(|t| t.measured))
                .collect(),
        })
    }

    /// One live sample; `faults` lists model inputs whose sensors are broken and what they
    /// read. Returns the targets in original units, then the raw terrain output if there is
    /// a terrain readout.
    pub fn live_step(&mut self, row: &[f64], faults: &[(usize, FaultKind)]) -> Result<Vec<f64>> {
        self.live
            .as_mut()
            .ok_or_else(|| Error::NotReady("start the live robot after training".into()))?
            .step(row, faults)
    }
}
