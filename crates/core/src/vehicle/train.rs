//! Trains: identical, uncoupled cars one behind the other.

use super::VehicleModel;

/// One car of a train.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainCar {
    /// Distance of the car centre behind the front of the train, m (the
    /// car's x = 0 is at track position `x_front − offset_m`).
    pub offset_m: f64,
    /// The car.
    pub model: VehicleModel,
}

/// A train of N cars. The cars are not coupled to each other (seed 003
/// §2.1 assembles the train from independent vehicle elements); every tyre
/// of every car is a contact with the track.
#[derive(Debug, Clone, PartialEq)]
pub struct Train {
    /// The cars, front first.
    pub cars: Vec<TrainCar>,
    /// Running speed, m/s.
    pub speed_m_per_s: f64,
}

impl Train {
    /// Track position of every tyre relative to the train front, m
    /// (x_tyre = x_front + offset; ≤ 0 behind the front), car by car.
    pub fn tyre_offsets_m(&self) -> impl Iterator<Item = f64> + '_ {
        self.cars.iter().flat_map(|c| {
            c.model
                .tyres
                .iter()
                .map(move |t| -c.offset_m + t.contact_m[0])
        })
    }

    /// (rear, front): the smallest and the largest tyre offset, m.
    pub fn tyre_extent_m(&self) -> (f64, f64) {
        self.tyre_offsets_m()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(r, f), x| {
                (r.min(x), f.max(x))
            })
    }

    /// `n` identical cars of `model`, spaced by `model.length_m + gap_m`,
    /// front first.
    pub fn uniform(model: &VehicleModel, n: usize, gap_m: f64, speed_m_per_s: f64) -> Train {
        let pitch = model.length_m + gap_m;
        Train {
            cars: (0..n)
                .map(|k| TrainCar {
                    offset_m: 0.5 * model.length_m + k as f64 * pitch,
                    model: model.clone(),
                })
                .collect(),
            speed_m_per_s,
        }
    }

    /// Total length from the front of the first car to the rear of the
    /// last, m.
    pub fn length_m(&self) -> f64 {
        self.cars
            .last()
            .map(|c| c.offset_m + 0.5 * c.model.length_m)
            .unwrap_or(0.0)
    }

    /// Total mass, kg.
    pub fn mass_kg(&self) -> f64 {
        self.cars.iter().map(|c| c.model.total_mass_kg).sum()
    }

    /// Number of DOFs over all cars.
    pub fn n_dofs(&self) -> usize {
        self.cars.iter().map(|c| c.model.n_dofs()).sum()
    }

    /// Number of tyres over all cars.
    pub fn n_tyres(&self) -> usize {
        self.cars.iter().map(|c| c.model.tyres.len()).sum()
    }
}
