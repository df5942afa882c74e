//! The physics of a case: each part built from its resolved input, with the
//! builder's errors worded in the file's terms (key path, value, what is
//! allowed), exactly as the checks made when the case is read.

use super::train::TrainSpec;
use super::vehicle::VehicleSpec;
use super::{CaseError, CaseSpec, Validator, bridge, modal};
use crate::Error;
use crate::fe::BridgeModel;
use crate::modal::ModalBasis;
use crate::vehicle::{Train, VehicleError, VehicleModel};

/// The FE model of the bridge of `spec`; errors name their key in `v`'s
/// file.
pub fn bridge_model(spec: &CaseSpec, v: &Validator<'_>) -> Result<BridgeModel, Error> {
    let input = bridge::resolve(spec, v)?;
    BridgeModel::build(&input).map_err(|e| bridge::explain(e, spec, v))
}

/// The modes of `bridge` as `[modal]` and `[damping]` of `spec` ask; errors
/// and warnings name their key in `v`'s file.
pub fn modal_basis(
    bridge: &BridgeModel,
    spec: &CaseSpec,
    v: &Validator<'_>,
) -> Result<ModalBasis, Error> {
    let mut basis =
        crate::modal::analyse_bridge(bridge, &spec.modal.options(), &spec.damping.model())
            .map_err(|e| modal::explain(e, &spec.modal, v))?;
    basis.warnings = basis.notes.iter().map(modal::describe).collect();
    Ok(basis)
}

/// The train of a case: `[train]` with its `[vehicle]`, cars spaced by
/// their length plus the gap. Errors are reported against `file`.
pub fn train(train: &TrainSpec, vehicle: Option<&VehicleSpec>, file: &str) -> Result<Train, Error> {
    let vehicle = vehicle.ok_or_else(|| {
        CaseError::invalid(
            file,
            "train.vehicle_file",
            "(missing)",
            "a train needs a vehicle: set train.vehicle_file or write a [vehicle] table",
        )
    })?;
    // A validated vehicle always resolves; one built in code may not.
    let input = vehicle
        .input()
        .map_err(|e| VehicleError::Assemble(e.message()))?;
    let model = VehicleModel::new(&input, train.passenger_load())?;
    Ok(Train::uniform(
        &model,
        train.cars as usize,
        train.car_gap_m,
        train.speed_m_per_s(),
    ))
}
