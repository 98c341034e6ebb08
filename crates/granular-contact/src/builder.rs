//! Building a [`ContactDynamics`] engine: `builder(scene, law, settings)` then `build()`, the
//! pattern every engine of the workspace follows (`EventDriven::builder`,
//! `SoftEngine::builder`).

use granular_core::Spin;
use granular_scene::Scene;
use granular_scene::wall::ParryVector;

use crate::engine::ContactDynamics;
use crate::error::ContactError;
use crate::law::ContactLaw;
use crate::settings::Settings;

/// A [`ContactDynamics`] engine to be built: a scene, its contact law and the settings of
/// the stepping and the solve (the step h among them).
#[derive(Debug, Clone)]
#[must_use = "a builder does nothing until `build` is called"]
pub struct ContactBuilder<V: ParryVector, S: Spin, L> {
    scene: Scene<V, S>,
    law: L,
    settings: Settings,
}

impl<V: ParryVector, S: Spin, L: ContactLaw<S>> ContactBuilder<V, S, L> {
    pub(crate) fn new(scene: Scene<V, S>, law: L, settings: Settings) -> Self {
        Self {
            scene,
            law,
            settings,
        }
    }

    /// Replaces the settings given to [`ContactDynamics::builder`].
    pub fn settings(mut self, settings: Settings) -> Self {
        self.settings = settings;
        self
    }

    /// The engine at t = 0.
    ///
    /// # Errors
    /// An invalid setting (h ≤ 0, θ outside [½, 1], …), a non-finite particle state, a pair
    /// or wall overlapping by more than the overlap tolerance (naming them), or a scene with
    /// Lees–Edwards boundaries (not modelled).
    pub fn build(self) -> Result<ContactDynamics<V, S, L>, ContactError> {
        ContactDynamics::new(self.scene, self.law, self.settings)
    }
}
