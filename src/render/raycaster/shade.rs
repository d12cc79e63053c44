//! A cell's lit colour: the lighting mode of the render applied to its colour and
//! gradient (semantics §5.8).

use super::*;

impl Tracer<'_> {
    /// The lit straight colour `(rgb clamped to [0, 1], alpha extinction)` of a cell seen
    /// along object-space direction `v`.
    #[inline(always)]
    pub(super) fn shade(&self, cell: &Cell, v: Vec3) -> ([f32; 3], f32) {
        let [r, g, b, a] = cell.rgba.0;
        let grad = cell.grad;
        let (fr, fg, fb, fa) = (b2f(r), b2f(g), b2f(b), b2f(a));
        let n = || Vec3::new(grad[0] as f32, grad[1] as f32, grad[2] as f32);
        let (f, s) = match &self.lighting {
            Lighting::Off => return ([fr, fg, fb], fa),
            Lighting::Exact(light) => {
                let s = if self.specular {
                    light.specular(n(), v)
                } else {
                    0.0
                };
                (light.diffuse_grad(grad), s)
            }
            Lighting::FastPerGradient(light, view) => {
                let s = if self.specular {
                    b2f(trn8(light.specular(n(), *view)))
                } else {
                    0.0
                };
                (b2f(trn8(light.diffuse_grad(grad))), s)
            }
            Lighting::FastFirstCome(light, view, table) => {
                let bin = fast_bin(grad);
                let s = if self.specular {
                    b2f(table.get(
                        &table.specular,
                        bin,
                        || trn8(light.specular(n(), *view)),
                        |b| b != 0,
                    ))
                } else {
                    0.0
                };
                let f = table.get(
                    &table.diffuse,
                    bin,
                    || trn8(light.diffuse_grad(grad)),
                    |_| true,
                );
                (b2f(f), s)
            }
            Lighting::FastBins(fast) => {
                let bin = fast_bin(grad);
                let s = if self.specular {
                    fast.specular[bin]
                } else {
                    0.0
                };
                (fast.diffuse[bin], s)
            }
        };
        let c = [min1(fr * f), min1(fg * f), min1(fb * f)];
        if self.specular {
            (c.map(|x| min1(x + s)), min1(fa + s))
        } else {
            (c, fa)
        }
    }
}
