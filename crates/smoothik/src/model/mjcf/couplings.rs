//! What each joint of the chain becomes: a variable of its own, a follower
//! of another chain joint (an `<equality><joint>` with a linear
//! `polycoef`, MJCF's mimic joint), locked, or held (a root free joint).
//!
//! `<equality><joint joint1 joint2 polycoef="a0 a1 a2 a3 a4">` makes
//! `joint1` follow `joint2`: `y - y0 = a0 + a1 (x - x0) + a2 (x - x0)^2 + ...`
//! with `y`, `x` the two joints' values and `y0`, `x0` their `ref`s. With
//! `a2 = a3 = a4 = 0` (linear) and both joints on the chain, `joint1` has
//! no variable of its own; without `joint2` it is locked at `y0 + a0`. A
//! relation between followers is composed down to the independent joint;
//! a loop of them is an error. A follower whose leader is off the chain is
//! handled as [`MimicMode`] says (independent with a warning by default,
//! locked with the leader at its `ref` for `Lock`); `Independent` ignores
//! every joint coupling (with a warning where it touches the chain). A
//! nonlinear coupling of a chain joint is an error naming both joints. An
//! inactive equality is ignored; one whose `joint1` is off the chain does
//! not constrain the chain and is ignored too.

use super::joints::JointType;
use super::loops::Context;
use super::names::arrows;
use super::MimicMode;
use crate::error::Result;

/// What a chain joint becomes in the model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Role {
    /// A free joint at the chain's root, held at its XML pose.
    Held,
    /// Held at this motion value (`qpos - ref`) \[rad or m\].
    Locked(f64),
    /// An independent joint with its own variable.
    Own,
    /// Motion value = `offset + multiplier * (motion value of chain joint
    /// leader)`, `leader` being an independent joint.
    Follower {
        leader: usize,
        multiplier: f64,
        offset: f64,
    },
}

/// How a joint's motion follows from another's, as written.
#[derive(Debug, Clone, Copy)]
enum Relation {
    /// Follows chain joint `leader`: `u = a0 + a1 u_leader`.
    Chain { leader: usize, a0: f64, a1: f64 },
    /// Constant motion value.
    Constant(f64),
}

/// The role of every chain joint (`cx.path.joints`); refuses ball joints
/// and nonlinear couplings on the chain; warns of held free joints and of
/// couplings it loosened.
pub(super) fn roles(
    cx: &Context<'_, '_>,
    mode: MimicMode,
    warnings: &mut Vec<String>,
) -> Result<Vec<Role>> {
    let mut roles = Vec::with_capacity(cx.path.joints.len());
    for (body, joint) in &cx.path.joints {
        roles.push(match joint.kind {
            JointType::Hinge | JointType::Slide => Role::Own,
            JointType::Free => {
                warnings.push(format!(
                    "{} is a free joint at the root of the chain: the chain's base is held at the \
                     pose the XML gives body {:?} (pass base to start the chain below it)",
                    cx.doc.describe(joint.element),
                    cx.tree.bodies[*body].name
                ));
                Role::Held
            }
            JointType::Ball => {
                return Err(cx.doc.error(
                    joint.element,
                    format!(
                        "is a ball joint of body {:?} (three rotations as a quaternion), which a \
                         chain of hinge and slide joints cannot hold (choose a chain without it)",
                        cx.tree.bodies[*body].name
                    ),
                ))
            }
        });
    }
    let relations = relations(cx, mode, warnings)?;
    compose(cx, &mut roles, &relations)?;
    Ok(roles)
}

/// The relation of each chain joint that an `<equality><joint>` couples.
fn relations(
    cx: &Context<'_, '_>,
    mode: MimicMode,
    warnings: &mut Vec<String>,
) -> Result<Vec<Option<Relation>>> {
    let mut out: Vec<Option<Relation>> = vec![None; cx.path.joints.len()];
    let mut source: Vec<Option<String>> = vec![None; cx.path.joints.len()];
    for section in cx.doc.root.children_named("equality") {
        for element in section.children_named("joint") {
            let attrs = cx.attrs(element, "equality")?;
            let Some(follower) = element.attr("joint1").and_then(|n| cx.path.joint_named(n)) else {
                continue;
            };
            if !attrs.boolean("active", true)? || cx.path.joints[follower].1.kind == JointType::Free
            {
                continue;
            }
            let here = cx.doc.describe(element);
            let leader_name = element.attr("joint2");
            let [a0, a1, a2, a3, a4] =
                attrs.floats::<5>("polycoef", [0.0, 1.0, 0.0, 0.0, 0.0], false)?;
            let coefficients = [a0, a1, a2, a3, a4];
            if coefficients.iter().any(|c| !c.is_finite()) {
                return Err(attrs.error(format!("polycoef must be finite, got {coefficients:?}")));
            }
            let follower_name = &cx.path.joints[follower].1.name;
            if mode == MimicMode::Independent {
                warnings.push(format!(
                    "{here} couples chain joint {follower_name:?} to {:?}: ignored, as \
                     mimic=\"independent\" asks",
                    leader_name.unwrap_or("a constant")
                ));
                continue;
            }
            if [a2, a3, a4].iter().any(|&c| c != 0.0) {
                return Err(cx.doc.error(
                    element,
                    format!(
                        "couples chain joint {follower_name:?} to joint {:?} by a polynomial of \
                         degree above 1 (polycoef=\"{a0} {a1} {a2} {a3} {a4}\"): only linear \
                         couplings become mimic joints (pass mimic=\"independent\" to ignore \
                         joint couplings)",
                        leader_name.unwrap_or("(none)")
                    ),
                ));
            }
            if let Some(first) = &source[follower] {
                return Err(cx.doc.error(
                    element,
                    format!("couples joint {follower_name:?}, which {first} couples already"),
                ));
            }
            source[follower] = Some(here.clone());
            out[follower] = match leader_name {
                None => Some(Relation::Constant(a0)),
                Some(name) => match cx.path.joint_named(name) {
                    Some(leader) if cx.path.joints[leader].1.kind != JointType::Free => {
                        Some(Relation::Chain { leader, a0, a1 })
                    }
                    _ => off_chain(cx, &here, follower_name, name, a0, mode, warnings)?,
                },
            };
        }
    }
    Ok(out)
}

/// A chain joint coupled to a joint off the chain.
fn off_chain(
    cx: &Context<'_, '_>,
    here: &str,
    follower: &str,
    leader: &str,
    a0: f64,
    mode: MimicMode,
    warnings: &mut Vec<String>,
) -> Result<Option<Relation>> {
    if !cx.tree.all_joints().any(|(_, j)| j.name == leader) {
        let unknown = super::names::unknown(
            "joint",
            leader,
            cx.tree.all_joints().map(|(_, j)| j.name.as_str()),
        );
        let unknown = unknown.to_string();
        return Err(super::element::mjcf_error(format!(
            "{here}: joint2: {}",
            unknown.strip_prefix("MJCF: ").unwrap_or(&unknown)
        )));
    }
    let head = format!(
        "{here} makes chain joint {follower:?} follow joint {leader:?}, which is not on the chain"
    );
    if mode == MimicMode::Lock {
        warnings.push(format!(
            "{head}: locked at its value with {leader:?} at its ref, as mimic=\"lock\" asks"
        ));
        return Ok(Some(Relation::Constant(a0)));
    }
    warnings.push(format!(
        "{head}: imported as an independent joint (pass mimic=\"lock\" to hold it instead, or choose \
         a chain that holds its leader)"
    ));
    Ok(None)
}

/// Composes the relations into roles: each follower follows an independent
/// joint or is locked; a loop is an error.
fn compose(cx: &Context<'_, '_>, roles: &mut [Role], relations: &[Option<Relation>]) -> Result<()> {
    for start in 0..roles.len() {
        if relations[start].is_none() || roles[start] != Role::Own {
            continue;
        }
        let (mut multiplier, mut offset) = (1.0, 0.0);
        let mut walked = vec![start];
        let mut current = start;
        let role = loop {
            match relations[current] {
                None => {
                    break if current == start {
                        Role::Own
                    } else {
                        follower(current, multiplier, offset)
                    }
                }
                Some(Relation::Constant(c)) => break Role::Locked(offset + multiplier * c),
                Some(Relation::Chain { leader, a0, a1 }) => {
                    offset += multiplier * a0;
                    multiplier *= a1;
                    if walked.contains(&leader) {
                        walked.push(leader);
                        let names: Vec<&str> = walked
                            .iter()
                            .map(|&k| cx.path.joints[k].1.name.as_str())
                            .collect();
                        return Err(super::element::mjcf_error(format!(
                            "<equality><joint> couplings form a loop: {}",
                            arrows(&names)
                        )));
                    }
                    walked.push(leader);
                    current = leader;
                }
            }
        };
        roles[start] = role;
    }
    Ok(())
}

fn follower(leader: usize, multiplier: f64, offset: f64) -> Role {
    Role::Follower {
        leader,
        multiplier,
        offset,
    }
}
