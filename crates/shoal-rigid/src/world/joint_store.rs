//! Joint storage (filled in when joints land).

use super::arena::Arena;
use crate::body::Body;
use crate::handle::JointHandle;
use crate::solver_data::SolverData;

#[derive(Default)]
pub(crate) struct JointStore {}

impl JointStore {
    pub fn clear_island_flags(&mut self) {}
    pub fn island_flag(&self, _h: JointHandle) -> bool {
        false
    }
    pub fn set_island_flag(&mut self, _h: JointHandle) {}
    pub fn init_velocity_constraints(
        &mut self,
        _ids: &[JointHandle],
        _d: &mut SolverData,
        _b: &Arena<Body>,
    ) {
    }
    pub fn solve_velocity_constraints(&mut self, _ids: &[JointHandle], _d: &mut SolverData) {}
    pub fn solve_position_constraints(
        &mut self,
        _ids: &[JointHandle],
        _d: &mut SolverData,
    ) -> bool {
        true
    }
}

impl super::World {
    pub fn destroy_joint(&mut self, h: JointHandle) -> crate::RigidResult<()> {
        Err(Self::dead_joint(h.0))
    }
}
