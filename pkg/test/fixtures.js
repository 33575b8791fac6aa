// Patches with known closed forms, built from first principles (not from the library's output).

/** Greville abscissae of a knot vector: the parameter each control point "sits" at. */
export function greville(knots, order) {
  const n = knots.length - order;
  const g = [];
  for (let i = 0; i < n; i++) {
    let s = 0;
    for (let k = 1; k < order; k++) s += knots[i + k];
    g.push(s / (order - 1));
  }
  return g;
}

// The plane z = A u + B v + C (linear precision of B-splines: control points at the Greville
// abscissae reproduce a linear function exactly), so S(u, v) = (u, v, A u + B v + C).
export const A = 0.5;
export const B = -0.25;
export const C = 1;

/** A bicubic, clamped, non-uniform 6x6 patch whose surface is exactly (u, v, A u + B v + C). */
export function planarBicubic() {
  const uknot = [0, 0, 0, 0, 0.2, 0.55, 1, 1, 1, 1];
  const vknot = [0, 0, 0, 0, 0.3, 0.4, 1, 1, 1, 1];
  const gu = greville(uknot, 4);
  const gv = greville(vknot, 4);
  const P = [];
  for (let i = 0; i < gv.length; i++) {
    for (let j = 0; j < gu.length; j++) P.push(gu[j], gv[i], A * gu[j] + B * gv[i] + C);
  }
  return { nu: 6, nv: 6, uorder: 4, vorder: 4, uknot, vknot, P };
}

/** The same plane with a square hole [0.3, 0.7]^2 cut by one polyline loop of sense 1. */
export function planarWithSquareHole() {
  return {
    ...planarBicubic(),
    'trimcurves.nloops': 1,
    'trimcurves.ncurves': [1],
    'trimcurves.n': [5],
    'trimcurves.order': [2],
    'trimcurves.knot': [0, 0, 1, 2, 3, 4, 4],
    'trimcurves.min': [0],
    'trimcurves.max': [4],
    'trimcurves.u': [0.3, 0.7, 0.7, 0.3, 0.3],
    'trimcurves.v': [0.3, 0.3, 0.7, 0.7, 0.3],
    'trimcurves.w': [1, 1, 1, 1, 1],
    'trimcurves.sense': [1],
  };
}

/** A quarter cylinder of radius 1 and height 2 (rational quadratic arc along u). */
export function quarterCylinder() {
  const h = Math.SQRT1_2;
  return {
    nu: 3, nv: 2, uorder: 3, vorder: 2,
    uknot: [0, 0, 0, 1, 1, 1],
    vknot: [0, 0, 1, 1],
    // Homogeneous (x w, y w, z w, w): the middle point (1, 1, z) has weight sqrt(1/2).
    Pw: [1, 0, 0, 1, h, h, 0, h, 0, 1, 0, 1, 1, 0, 2, 1, h, h, 2 * h, h, 0, 1, 2, 1],
  };
}

/** The bilinear patch (u, v, u v). */
export function bilinear() {
  return {
    nu: 2, nv: 2, uorder: 2, vorder: 2,
    uknot: [0, 0, 1, 1], vknot: [0, 0, 1, 1],
    P: [0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 1],
  };
}

export function close(a, b, eps = 1e-12) {
  return Math.abs(a - b) <= eps * Math.max(1, Math.abs(a), Math.abs(b));
}
