//! `geometry save`'s script: the `geometry` commands that recreate a set of primitives.

use super::Primitives;
use std::fmt::Write as _;

/// A Tcl script of one `geometry sphere|polygon|line …` command per primitive, in the
/// set's order. Numbers are written in their shortest form that reads back as the same
/// 32-bit float, so the primitives it makes are the set's exactly; their ids are the ones
/// the session running it hands out.
pub fn script(set: &Primitives) -> String {
    let mut out = String::from("# VFleet geometric primitives, written by geometry save.\n");
    for (id, p) in set.iter() {
        let args: Vec<String> = p.args().iter().map(|x| format!("{x}")).collect();
        let _ = writeln!(out, "# primitive {id}");
        let _ = writeln!(out, "geometry {} {}", p.kind(), args.join(" "));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::super::Primitive;
    use super::*;
    use glam::Vec3;

    #[test]
    fn one_command_per_primitive_with_round_trip_numbers() {
        let mut s = Primitives::new();
        s.add(Primitive::Sphere {
            centre: Vec3::new(0.1, -0.2, 0.3),
            radius: 0.05,
            rgba: [1.0, 0.5, 0.0, 0.7],
        })
        .unwrap();
        s.add(Primitive::Polygon {
            rgba: [0.0, 0.0, 1.0, 0.25],
            vertices: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
        })
        .unwrap();
        let text = script(&s);
        let cmds: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
        assert_eq!(
            cmds,
            [
                "geometry sphere 0.1 -0.2 0.3 0.05 1 0.5 0 0.7",
                "geometry polygon 0 0 1 0.25 0 0 0 1 0 0 0 1 0",
            ]
        );
        for w in cmds[0].split(' ').skip(2) {
            let x: f32 = w.parse().unwrap();
            assert_eq!(format!("{x}"), w);
        }
    }
}
