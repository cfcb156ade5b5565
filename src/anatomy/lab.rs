//! CIELAB and CIEDE2000: how far apart two colours look.
//!
//! sRGB codes are decoded with the sRGB transfer curve, turned into CIE XYZ with the
//! sRGB primaries and D65 white, and into CIELAB against D65. Colour differences are
//! CIEDE2000 (Sharma, Wu and Dalal 2005, "The CIEDE2000 color-difference formula:
//! implementation notes, supplementary test data, and mathematical observations"), with
//! `kL = kC = kH = 1`. Computed in `f64`; nothing here is on a hot path.

/// A CIELAB colour: `l` in 0–100, `a` and `b` roughly −128–128.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lab {
    /// Lightness L*.
    pub l: f64,
    /// Green–red a*.
    pub a: f64,
    /// Blue–yellow b*.
    pub b: f64,
}

/// The sRGB decoding of one 8-bit code to linear light in `[0, 1]`.
fn decode(c: u8) -> f64 {
    let v = c as f64 / 255.0;
    if v <= 0.04045 {
        v / 12.92
    } else {
        ((v + 0.055) / 1.055).powf(2.4)
    }
}

impl Lab {
    /// The CIELAB colour of an 8-bit sRGB triple (D65).
    pub fn from_srgb8(rgb: [u8; 3]) -> Lab {
        Lab::from_linear(rgb.map(decode))
    }

    /// The CIELAB colour of an sRGB-encoded triple in `[0, 1]` (D65).
    pub fn from_srgb(rgb: [f32; 3]) -> Lab {
        Lab::from_linear(rgb.map(|c| {
            let v = c.clamp(0.0, 1.0) as f64;
            if v <= 0.04045 {
                v / 12.92
            } else {
                ((v + 0.055) / 1.055).powf(2.4)
            }
        }))
    }

    /// The CIELAB colour of linear sRGB light (D65).
    fn from_linear([r, g, b]: [f64; 3]) -> Lab {
        let x = 0.4124564 * r + 0.3575761 * g + 0.1804375 * b;
        let y = 0.2126729 * r + 0.7151522 * g + 0.0721750 * b;
        let z = 0.0193339 * r + 0.1191920 * g + 0.9503041 * b;
        let f = |t: f64| {
            let d = 6.0 / 29.0;
            if t > d * d * d {
                t.cbrt()
            } else {
                t / (3.0 * d * d) + 4.0 / 29.0
            }
        };
        let (fx, fy, fz) = (f(x / 0.95047), f(y), f(z / 1.08883));
        Lab {
            l: 116.0 * fy - 16.0,
            a: 500.0 * (fx - fy),
            b: 200.0 * (fy - fz),
        }
    }

    /// Hue angle of a*b* in degrees, `[0, 360)`.
    pub fn hue(&self) -> f64 {
        self.b.atan2(self.a).to_degrees().rem_euclid(360.0)
    }

    /// Chroma C*.
    pub fn chroma(&self) -> f64 {
        self.a.hypot(self.b)
    }
}

/// The CIEDE2000 difference of `x` and `y`.
pub fn delta_e2000(x: Lab, y: Lab) -> f64 {
    use std::f64::consts::PI;
    let rad = |d: f64| d * PI / 180.0;
    let (c1, c2) = (x.a.hypot(x.b), y.a.hypot(y.b));
    let cm = 0.5 * (c1 + c2);
    let cm7 = cm.powi(7);
    let g = 0.5 * (1.0 - (cm7 / (cm7 + 25f64.powi(7))).sqrt());
    let (a1, a2) = ((1.0 + g) * x.a, (1.0 + g) * y.a);
    let (c1, c2) = (a1.hypot(x.b), a2.hypot(y.b));
    let hue = |b: f64, a: f64| {
        if a == 0.0 && b == 0.0 {
            0.0
        } else {
            b.atan2(a).to_degrees().rem_euclid(360.0)
        }
    };
    let (h1, h2) = (hue(x.b, a1), hue(y.b, a2));
    let dl = y.l - x.l;
    let dc = c2 - c1;
    let dh = if c1 * c2 == 0.0 {
        0.0
    } else if (h2 - h1).abs() <= 180.0 {
        h2 - h1
    } else if h2 - h1 > 180.0 {
        h2 - h1 - 360.0
    } else {
        h2 - h1 + 360.0
    };
    let dhh = 2.0 * (c1 * c2).sqrt() * rad(dh / 2.0).sin();
    let lm = 0.5 * (x.l + y.l);
    let cm = 0.5 * (c1 + c2);
    let hm = if c1 * c2 == 0.0 {
        h1 + h2
    } else if (h1 - h2).abs() <= 180.0 {
        0.5 * (h1 + h2)
    } else if h1 + h2 < 360.0 {
        0.5 * (h1 + h2 + 360.0)
    } else {
        0.5 * (h1 + h2 - 360.0)
    };
    let t = 1.0 - 0.17 * rad(hm - 30.0).cos()
        + 0.24 * rad(2.0 * hm).cos()
        + 0.32 * rad(3.0 * hm + 6.0).cos()
        - 0.20 * rad(4.0 * hm - 63.0).cos();
    let dtheta = 30.0 * (-((hm - 275.0) / 25.0).powi(2)).exp();
    let cm7 = cm.powi(7);
    let rc = 2.0 * (cm7 / (cm7 + 25f64.powi(7))).sqrt();
    let l50 = (lm - 50.0).powi(2);
    let sl = 1.0 + 0.015 * l50 / (20.0 + l50).sqrt();
    let sc = 1.0 + 0.045 * cm;
    let sh = 1.0 + 0.015 * cm * t;
    let rt = -rad(2.0 * dtheta).sin() * rc;
    let (ql, qc, qh) = (dl / sl, dc / sc, dhh / sh);
    (ql * ql + qc * qc + qh * qh + rt * qc * qh).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lab(l: f64, a: f64, b: f64) -> Lab {
        Lab { l, a, b }
    }

    /// Pairs from Sharma, Wu and Dalal's supplementary test data, with their published
    /// differences (to 4 decimals).
    #[test]
    fn ciede2000_known_answers() {
        let cases = [
            (
                lab(50.0, 2.6772, -79.7751),
                lab(50.0, 0.0, -82.7485),
                2.0425,
            ),
            (
                lab(50.0, 3.1571, -77.2803),
                lab(50.0, 0.0, -82.7485),
                2.8615,
            ),
            (lab(50.0, 0.0, 0.0), lab(50.0, -1.0, 2.0), 2.3669),
            (lab(50.0, 2.5, 0.0), lab(73.0, 25.0, -18.0), 27.1492),
            (lab(50.0, 2.5, 0.0), lab(61.0, -5.0, 29.0), 22.8977),
            (
                lab(60.2574, -34.0099, 36.2677),
                lab(60.4626, -34.1751, 39.4387),
                1.2644,
            ),
        ];
        for (x, y, want) in cases {
            let got = delta_e2000(x, y);
            assert!((got - want).abs() < 5e-4, "{x:?} {y:?}: {got} vs {want}");
            assert!((delta_e2000(y, x) - want).abs() < 5e-4, "not symmetric");
        }
        assert_eq!(
            delta_e2000(lab(40.0, 10.0, -5.0), lab(40.0, 10.0, -5.0)),
            0.0
        );
    }

    #[test]
    fn srgb_to_lab_known_values() {
        let w = Lab::from_srgb8([255, 255, 255]);
        assert!(
            (w.l - 100.0).abs() < 0.01 && w.a.abs() < 0.01 && w.b.abs() < 0.01,
            "{w:?}"
        );
        let k = Lab::from_srgb8([0, 0, 0]);
        assert!(k.l.abs() < 1e-9, "{k:?}");
        // sRGB red is about L 53.24, a 80.09, b 67.20.
        let r = Lab::from_srgb8([255, 0, 0]);
        assert!(
            (r.l - 53.24).abs() < 0.05 && (r.a - 80.09).abs() < 0.1,
            "{r:?}"
        );
        assert!((r.b - 67.20).abs() < 0.1, "{r:?}");
    }
}
