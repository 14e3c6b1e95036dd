//! What the window shows: the plan and what is drawn with it. The 3-D scene and the plots
//! are rebuilt only when it changes.

use std::sync::Arc;

use crate::planner::Plan;
use crate::recorded::Comparison;
use crate::robot::JointPath;

/// The plan, the pinned baseline (with its joint path), the joint path and the recorded
/// log. Compared by identity
/// ([`Shown::same`]), which holding the `Arc`s makes sound: compared by address alone, a
/// freed plan's address could be reused by the next one.
#[derive(Clone)]
pub struct Shown {
    pub plan: Arc<Plan>,
    pub baseline: Option<Arc<Plan>>,
    pub baseline_joints: Option<Arc<JointPath>>,
    pub joints: Option<Arc<JointPath>>,
    pub recorded: Option<Arc<Comparison>>,
}

impl Shown {
    /// The same plan, baseline, joint path and log (the very objects).
    pub fn same(&self, o: &Shown) -> bool {
        fn same<T>(a: &Option<Arc<T>>, b: &Option<Arc<T>>) -> bool {
            match (a, b) {
                (Some(a), Some(b)) => Arc::ptr_eq(a, b),
                (None, None) => true,
                _ => false,
            }
        }
        Arc::ptr_eq(&self.plan, &o.plan)
            && same(&self.baseline, &o.baseline)
            && same(&self.baseline_joints, &o.baseline_joints)
            && same(&self.joints, &o.joints)
            && same(&self.recorded, &o.recorded)
    }
}
