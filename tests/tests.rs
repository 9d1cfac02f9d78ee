//! Workspace tests, by topic. They read only `hands/` and `objects/` and use fixed seeds.

mod cli_plan;
mod cli_quality;
mod hands;
mod objects;
mod shared_collision;
mod shared_data;
mod shared_hands;
mod shared_planner;

/// One finger per tip link, the first the thumb, each with `tip` and a 10 N limit: the
/// sidecars the suites over `../shared/data/hands` write for URDFs that carry none.
fn fingers(tips: &[&str], tip: hand_kinematics::Tip) -> Vec<hand_kinematics::FingerSpec> {
    tips.iter()
        .enumerate()
        .map(|(i, t)| hand_kinematics::FingerSpec {
            name: t.to_string(),
            tip_link: t.to_string(),
            tip: tip.clone(),
            thumb: i == 0,
            max_force: 10.0,
        })
        .collect()
}
