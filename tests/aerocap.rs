//! The one integration-test binary (one link step for the whole suite).
//! `validation_*`: against a published or independent reference; `regression_*`: pinned.

#[path = "suite/aim.rs"]
mod aim;
#[path = "suite/campaign_integrity.rs"]
mod campaign_integrity;
#[path = "suite/campaigns.rs"]
mod campaigns;
#[path = "suite/cli.rs"]
mod cli;
#[path = "suite/cli_edges.rs"]
mod cli_edges;
#[path = "suite/common.rs"]
mod common;
#[path = "suite/end_states.rs"]
mod end_states;
#[path = "suite/feasibility.rs"]
mod feasibility;
#[path = "suite/fnpag_modes.rs"]
mod fnpag_modes;
#[path = "suite/inputs.rs"]
mod inputs;
#[path = "suite/lanes.rs"]
mod lanes;
#[path = "suite/missions.rs"]
mod missions;
#[path = "suite/navigation.rs"]
mod navigation;
#[path = "suite/planets.rs"]
mod planets;
#[path = "suite/predguid_parts.rs"]
mod predguid_parts;
#[path = "suite/regression.rs"]
mod regression;
#[path = "suite/sampling.rs"]
mod sampling;
#[path = "suite/sensitivity.rs"]
mod sensitivity;
#[path = "suite/validation_acceptance.rs"]
mod validation_acceptance;
#[path = "suite/validation_adaptive.rs"]
mod validation_adaptive;
#[path = "suite/validation_arrival.rs"]
mod validation_arrival;
#[path = "suite/validation_budget.rs"]
mod validation_budget;
#[path = "suite/validation_coast.rs"]
mod validation_coast;
#[path = "suite/validation_confidence.rs"]
mod validation_confidence;
#[path = "suite/validation_dispersed.rs"]
mod validation_dispersed;
#[path = "suite/validation_dynamics.rs"]
mod validation_dynamics;
#[path = "suite/validation_frames.rs"]
mod validation_frames;
#[path = "suite/validation_kepler.rs"]
mod validation_kepler;
#[path = "suite/validation_predguid.rs"]
mod validation_predguid;
#[path = "suite/validation_predictor.rs"]
mod validation_predictor;
#[path = "suite/winds.rs"]
mod winds;
