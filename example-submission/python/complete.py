#!/usr/bin/env python3
"""A complete and correct submission in Python (standard library only), graded over the
process protocol:

    cargo run --release -- grade --cmd "python3 example-submission/python/complete.py"

It speaks JSON-RPC 2.0, one JSON object per line on stdin/stdout (fixtures/protocol.schema.json),
and implements every method of the protocol, so it scores 100 %. Unlike student.py it has no
mistakes; the routes are a student's, not the oracle's:

- pseudoinverse from a one-sided Jacobi SVD, with the rank policy of the README (singular
  values <= 1e-10 * scale are zero; in Task Priority the scale of J2 P1 is max(|J1|_F, |J2|_F));
- the clearance over the skeleton O_{i-1} -> O_{i-1} + d_i z_{i-1} -> O_i, and its exact
  gradient J_m^T u with the closest point held fixed on its link;
- Newton-Euler in the base frame; M, g and the energy from the link Jacobians and velocities;
  the Christoffel factorization S from the partial derivatives of M by complex-step
  differentiation (exact to round-off: Im M(q + i h e_k) / h);
- Exercise 2 from its closed forms (the corrected ones of the official solution), and
  Exercise 4's bang-bang and g/2.
"""
import cmath
import json
import math
import re
import sys
import traceback

# ---------------------------------------------------------------- small linear algebra

def matmul(a, b):
    bt = list(zip(*b))
    return [[sum(x * y for x, y in zip(row, col)) for col in bt] for row in a]

def transpose(a):
    return [list(r) for r in zip(*a)]

def matvec(a, x):
    return [sum(r[k] * x[k] for k in range(len(x))) for r in a]

def identity(n):
    return [[1.0 if i == k else 0.0 for k in range(n)] for i in range(n)]

def frobenius(a):
    return math.sqrt(sum(x * x for row in a for x in row))

def svd(a):
    """A = U diag(s) V^T by one-sided Jacobi rotations on the columns of A (or of A^T when A
    is wide): returns (U columns, s, V columns), singular values in decreasing order."""
    rows, cols = len(a), len(a[0])
    if rows < cols:
        u, s, v = svd(transpose(a))
        return v, s, u
    w = [[a[i][j] for i in range(rows)] for j in range(cols)]  # columns of A
    v = [[1.0 if i == j else 0.0 for i in range(cols)] for j in range(cols)]  # columns of V
    for _ in range(60):
        rotated = False
        for p in range(cols - 1):
            for r in range(p + 1, cols):
                wp, wr = w[p], w[r]
                alpha = sum(x * x for x in wp)
                beta = sum(x * x for x in wr)
                gamma = sum(x * y for x, y in zip(wp, wr))
                if gamma == 0.0 or abs(gamma) <= 1e-15 * math.sqrt(alpha * beta):
                    continue
                rotated = True
                zeta = (beta - alpha) / (2.0 * gamma)
                t = math.copysign(1.0, zeta) / (abs(zeta) + math.sqrt(1.0 + zeta * zeta))
                c = 1.0 / math.sqrt(1.0 + t * t)
                s = c * t
                w[p] = [c * x - s * y for x, y in zip(wp, wr)]
                w[r] = [s * x + c * y for x, y in zip(wp, wr)]
                vp, vr = v[p], v[r]
                v[p] = [c * x - s * y for x, y in zip(vp, vr)]
                v[r] = [s * x + c * y for x, y in zip(vp, vr)]
        if not rotated:
            break
    sigma = [math.sqrt(sum(x * x for x in col)) for col in w]
    order = sorted(range(cols), key=lambda j: -sigma[j])
    u = [[x / sigma[j] for x in w[j]] if sigma[j] > 0.0 else [0.0] * rows for j in order]
    return u, [sigma[j] for j in order], [v[j] for j in order]

def pinv(a, reference=0.0):
    """Moore-Penrose pseudoinverse (n x m of an m x n A): singular values at or below
    1e-10 * max(sigma_max, reference) are zero (round-off), the others are inverted."""
    rows, cols = len(a), len(a[0])
    u, s, v = svd(a)
    scale = max(s[0] if s else 0.0, reference)
    out = [[0.0] * rows for _ in range(cols)]
    for uj, sj, vj in zip(u, s, v):
        if sj <= 1e-10 * scale:
            continue
        for i in range(cols):
            f = vj[i] / sj
            row = out[i]
            for k in range(rows):
                row[k] += f * uj[k]
    return out

def null_projector(jp, j):
    """I - J# J."""
    n = len(jp)
    jpj = matmul(jp, j)
    return [[(1.0 if i == k else 0.0) - jpj[i][k] for k in range(n)] for i in range(n)]

# ---------------------------------------------------------------- 3-vectors

def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]

def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]

def add(a, b):
    return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]

def sub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]

def scale(k, a):
    return [k * a[0], k * a[1], k * a[2]]

def rot(r, v):
    return [r[0][0] * v[0] + r[0][1] * v[1] + r[0][2] * v[2],
            r[1][0] * v[0] + r[1][1] * v[1] + r[1][2] * v[2],
            r[2][0] * v[0] + r[2][1] * v[1] + r[2][2] * v[2]]

def zaxis(r):
    return [r[0][2], r[1][2], r[2][2]]

def rotated_inertia(r, inertia):
    """R I R^T."""
    ri = [[sum(r[i][k] * inertia[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    return [[sum(ri[i][k] * r[j][k] for k in range(3)) for j in range(3)] for i in range(3)]

# ---------------------------------------------------------------- robots and chains

ANGLE = re.compile(r"^\s*([+-]?)\s*(\d+(?:\.\d*)?)?\s*\*?\s*pi\s*(?:/\s*(\d+(?:\.\d*)?))?\s*$")

def angle(x):
    """A number, or a string such as "pi/2" or "-3*pi/4"."""
    if not isinstance(x, str):
        return float(x)
    m = ANGLE.match(x)
    if not m:
        return float(x)
    sign = -1.0 if m.group(1) == "-" else 1.0
    k = float(m.group(2)) if m.group(2) else 1.0
    d = float(m.group(3)) if m.group(3) else 1.0
    return sign * k * math.pi / d

class Link:
    __slots__ = ("revolute", "alpha", "a", "d", "theta", "ca", "sa", "mass", "com", "inertia")

    def __init__(self, row):
        self.revolute = row["type"] == "R"
        self.alpha = angle(row["alpha"])
        self.a = float(row["a"])
        self.d = float(row.get("d", 0.0))
        self.theta = angle(row.get("theta", 0.0))
        self.ca, self.sa = math.cos(self.alpha), math.sin(self.alpha)
        self.mass = float(row.get("mass", 0.0))
        self.com = [float(x) for x in row.get("com", [0.0, 0.0, 0.0])]
        self.inertia = [[float(x) for x in r] for r in row.get("inertia", [[0.0] * 3] * 3)]

def chain_of(rows):
    return [Link(r) for r in rows]

def robot_of(p):
    return chain_of(p["links"]), [float(x) for x in p["gravity"]]

# ---------------------------------------------------------------- kinematics (standard DH)

def frames(links, q, cos=math.cos, sin=math.sin):
    """[(R_i, o_i)] for frames 0..n: T_i = Rz(theta) Tz(d) Tx(a) Rx(alpha). With cmath's
    cos and sin, q may be complex (complex-step differentiation)."""
    r = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    o = [0.0, 0.0, 0.0]
    out = [(r, o)]
    for link, qi in zip(links, q):
        if link.revolute:
            theta, d = link.theta + qi, link.d
        else:
            theta, d = link.theta, link.d + qi
        ct, st = cos(theta), sin(theta)
        ca, sa, a = link.ca, link.sa, link.a
        o = add(o, rot(r, [a * ct, a * st, d]))
        local = [[ct, -st * ca, st * sa], [st, ct * ca, -ct * sa], [0.0, sa, ca]]
        r = [[r[i][0] * local[0][j] + r[i][1] * local[1][j] + r[i][2] * local[2][j] for j in range(3)] for i in range(3)]
        out.append((r, o))
    return out

def point_jacobian(links, f, link, p):
    """Geometric Jacobian (6 x n) of the point p fixed on link `link` (0 = base): columns of
    the joints after it are zero."""
    n = len(links)
    cols = []
    for j in range(n):
        if j >= link:
            cols.append([0.0] * 6)
            continue
        z = zaxis(f[j][0])
        if links[j].revolute:
            cols.append(cross(z, sub(p, f[j][1])) + z)
        else:
            cols.append(z + [0.0, 0.0, 0.0])
    return transpose(cols)

def jacobian(links, q):
    f = frames(links, q)
    return point_jacobian(links, f, len(links), f[-1][1])

# ---------------------------------------------------------------- clearance

def closest_on_segment(a, b, c):
    ab = sub(b, a)
    len2 = dot(ab, ab)
    t = min(1.0, max(0.0, dot(sub(c, a), ab) / len2)) if len2 > 0.0 else 0.0
    return t, add(a, scale(t, ab))

def clearance(links, q, center, radius):
    """H = min over the skeleton of |p - C| - r, the closest point P_m and grad H = J_m^T u."""
    f = frames(links, q)
    best = None  # (distance, point, link it is fixed on)
    for i in range(1, len(links) + 1):
        link = links[i - 1]
        (r0, o0), (_, o1) = f[i - 1], f[i]
        d = link.d + (0.0 if link.revolute else q[i - 1])
        knee = add(o0, scale(d, zaxis(r0)))
        pieces = [(s, e) for s, e in ((o0, knee), (knee, o1)) if dot(sub(e, s), sub(e, s)) > 0.0]
        if not pieces:
            pieces = [(o1, o1)]  # a link of no length: the single point O_i
        for k, (s, e) in enumerate(pieces):
            t, p = closest_on_segment(s, e, center)
            dist = math.sqrt(dot(sub(p, center), sub(p, center)))
            # The start vertex O_{i-1} is fixed on link i-1, every other point on link i.
            on = i - 1 if (k == 0 and t == 0.0) else i
            if best is None or dist < best[0]:
                best = (dist, p, on)
    dist, p, on = best
    u = scale(1.0 / dist, sub(p, center))
    jm = point_jacobian(links, f, on, p)
    gradient = [sum(jm[r][j] * u[r] for r in range(3)) for j in range(len(links))]
    return {"clearance": dist - radius, "closest_point": p, "gradient": gradient}

# ---------------------------------------------------------------- redundancy resolution

def projected_gradient(j, v, alpha, grad):
    jp = pinv(j)
    null = null_projector(jp, j)
    return [x + alpha * y for x, y in zip(matvec(jp, v), matvec(null, grad))]

def task_priority(j1, v1, j2, v2):
    """q = J1# v1 + (J2 P1)# (v2 - J2 J1# v1), the rank of J2 P1 measured against
    max(|J1|_F, |J2|_F)."""
    j1p = pinv(j1)
    q1 = matvec(j1p, v1)
    b = matmul(j2, null_projector(j1p, j1))
    bp = pinv(b, max(frobenius(j1), frobenius(j2)))
    residual = [x - y for x, y in zip(v2, matvec(j2, q1))]
    return [x + y for x, y in zip(q1, matvec(bp, residual))]

# ---------------------------------------------------------------- dynamics

def newton_euler(links, gravity, q, dq, ddq, with_gravity, wrench):
    """tau = NE(q, dq, ddq; F_e), recursions in the base frame; F_e = (f, mu) is the wrench the
    end effector exerts on the environment (moment about O_n)."""
    n = len(links)
    f = frames(links, q)
    w, dw = [0.0] * 3, [0.0] * 3
    acc = scale(-1.0, gravity) if with_gravity else [0.0] * 3  # acceleration of O_0
    state = []
    for i, link in enumerate(links):
        z = zaxis(f[i][0])
        r = sub(f[i + 1][1], f[i][1])
        if link.revolute:
            w_new = add(w, scale(dq[i], z))
            dw = add(add(dw, scale(ddq[i], z)), cross(w, scale(dq[i], z)))
            w = w_new
            acc = add(add(acc, cross(dw, r)), cross(w, cross(w, r)))
        else:
            acc = add(add(add(acc, scale(ddq[i], z)), scale(2.0 * dq[i], cross(w, z))), add(cross(dw, r), cross(w, cross(w, r))))
        ri = f[i + 1][0]
        rc = rot(ri, link.com)
        a_c = add(add(acc, cross(dw, rc)), cross(w, cross(w, rc)))
        state.append((z, r, rc, a_c, w, dw, rotated_inertia(ri, link.inertia)))
    force = [float(x) for x in wrench[:3]] if wrench else [0.0] * 3
    moment = [float(x) for x in wrench[3:]] if wrench else [0.0] * 3
    tau = [0.0] * n
    for i in reversed(range(n)):
        link = links[i]
        z, r, rc, a_c, wi, dwi, inertia = state[i]
        m = link.mass
        f_next = force
        force = add(f_next, scale(m, a_c))
        moment = add(add(add(moment, cross(r, f_next)), cross(add(r, rc), scale(m, a_c))), add(rot(inertia, dwi), cross(wi, rot(inertia, wi))))
        tau[i] = dot(moment, z) if link.revolute else dot(force, z)
    return tau

def link_jacobians(links, q, cos=math.cos, sin=math.sin):
    """For each link: its mass, the linear Jacobian columns of its centre of mass, the
    angular ones, its inertia about the centre of mass in base axes, and p_ci."""
    f = frames(links, q, cos, sin)
    n = len(links)
    out = []
    for i, link in enumerate(links):
        ri, oi = f[i + 1]
        pc = add(oi, rot(ri, link.com))
        jv, jw = [], []
        for j in range(i + 1):
            z = zaxis(f[j][0])
            if links[j].revolute:
                jv.append(cross(z, sub(pc, f[j][1])))
                jw.append(z)
            else:
                jv.append(z)
                jw.append([0.0, 0.0, 0.0])
        out.append((link.mass, jv, jw, rotated_inertia(ri, link.inertia), pc))
    return out

def inertia_matrix(links, q, cos=math.cos, sin=math.sin):
    """M = sum_i m_i Jv_i^T Jv_i + Jw_i^T I_i Jw_i."""
    n = len(links)
    m = [[0.0] * n for _ in range(n)]
    for mass, jv, jw, inertia, _ in link_jacobians(links, q, cos, sin):
        iw = [rot(inertia, col) for col in jw]
        for j in range(len(jv)):
            for k in range(j + 1):
                x = mass * dot(jv[j], jv[k]) + dot(jw[j], iw[k])
                m[j][k] += x
                if k != j:
                    m[k][j] += x
    return m

def gravity_terms(links, gravity, q):
    """g = -sum_i m_i Jv_i^T g0."""
    n = len(links)
    g = [0.0] * n
    for mass, jv, _, _, _ in link_jacobians(links, q):
        for j, col in enumerate(jv):
            g[j] -= mass * dot(col, gravity)
    return g

def velocity_terms(links, q, dq):
    return newton_euler(links, [0.0] * 3, q, dq, [0.0] * len(q), False, None)

STEP = 1e-20  # complex step

def factorization(links, q, dq):
    """Christoffel: S_ij = sum_k 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) dq_k, the partials
    by complex-step differentiation of M."""
    n = len(q)
    partials = []
    for k in range(n):
        qk = [complex(x) for x in q]
        qk[k] += 1j * STEP
        mk = inertia_matrix(links, qk, cmath.cos, cmath.sin)
        partials.append([[x.imag / STEP for x in row] for row in mk])
    return [[0.5 * sum((partials[k][i][j] + partials[j][i][k] - partials[i][j][k]) * dq[k] for k in range(n)) for j in range(n)] for i in range(n)]

def energy(links, gravity, q, dq):
    """T = sum_i 1/2 m_i |v_ci|^2 + 1/2 w_i^T I_i w_i (forward recursion of the link velocities),
    U = -sum_i m_i g0^T p_ci."""
    f = frames(links, q)
    w, v = [0.0] * 3, [0.0] * 3  # angular velocity of the link, velocity of its origin
    kinetic = potential = 0.0
    for i, link in enumerate(links):
        z = zaxis(f[i][0])
        r = sub(f[i + 1][1], f[i][1])
        if link.revolute:
            w = add(w, scale(dq[i], z))
            v = add(v, cross(w, r))
        else:
            v = add(add(v, cross(w, r)), scale(dq[i], z))
        ri, oi = f[i + 1]
        rc = rot(ri, link.com)
        vc = add(v, cross(w, rc))
        kinetic += 0.5 * link.mass * dot(vc, vc) + 0.5 * dot(w, rot(rotated_inertia(ri, link.inertia), w))
        potential -= link.mass * dot(gravity, add(oi, rc))
    return {"kinetic": kinetic, "potential": potential}

def sign(x):
    return (x > 0) - (x < 0)

# ---------------------------------------------------------------- Exercise 2 (closed forms)

def ex2_coefficients(p):
    rx, _, rz = p["rc1"]
    k = p["l2"] + p["rc2x"]
    ic1, ic2, m1, m2 = p["ic1"], p["ic2"], p["m1"], p["m2"]
    return [ic1[1][1] + ic2[0] + m1 * (rx * rx + rz * rz), ic2[1] - ic2[0] + m2 * k * k, ic2[2] + m2 * k * k, -m2 * k, -m1 * rx, -m1 * rz]

def ex2_regressor(g0, q, dq, ddq):
    s1, c1, s2, c2 = math.sin(q[0]), math.cos(q[0]), math.sin(q[1]), math.cos(q[1])
    return [[ddq[0], c2 * c2 * ddq[0] - 2.0 * s2 * c2 * dq[0] * dq[1], 0.0, g0 * s1 * c2, g0 * s1, g0 * c1],
            [0.0, s2 * c2 * dq[0] * dq[0], ddq[1], g0 * c1 * s2, 0.0, 0.0]]

def ex2_inertia(a, q):
    c2 = math.cos(q[1])
    return [[a[0] + a[1] * c2 * c2, 0.0], [0.0, a[2]]]

def ex2_factorization(a, q, dq):
    cs = math.cos(q[1]) * math.sin(q[1])
    return [[-a[1] * dq[1] * cs, -a[1] * dq[0] * cs], [a[1] * dq[0] * cs, 0.0]]

def ex2_gravity(a, g0, q):
    s1, c1, s2, c2 = math.sin(q[0]), math.cos(q[0]), math.sin(q[1]), math.cos(q[1])
    return [g0 * (a[3] * s1 * c2 + a[4] * s1 + a[5] * c1), a[3] * g0 * c1 * s2]

def wrap(x):
    y = (x + math.pi) % (2.0 * math.pi) - math.pi
    return y + 2.0 * math.pi if y <= -math.pi else y

def ex2_equilibria(a):
    """g(q) = 0: cos q1 = 0 with cos q2 = -a5/a4 (if |a5| <= |a4|), or q2 = 0 or pi with
    the half-angle roots of g1 = 0 for q1."""
    a4, a5, a6 = a[3], a[4], a[5]
    out = []
    if abs(a5) <= abs(a4):
        q2 = math.acos(-a5 / a4)
        for q1 in (math.pi / 2.0, -math.pi / 2.0):
            for s in (1.0, -1.0):
                out.append([q1, wrap(s * q2)])
    for q2, k in ((0.0, a4 + a5), (math.pi, a5 - a4)):
        root = math.sqrt(k * k + a6 * a6)
        for s in (1.0, -1.0):
            out.append([wrap(2.0 * math.atan((k + s * root) / a6)), q2])
    unique = []
    for e in out:
        if not any(all(abs(wrap(u[i] - e[i])) < 1e-12 for i in range(2)) for u in unique):
            unique.append(e)
    return unique

def ex2_tip_acceleration(p, q, force):
    """J_yz M^-1 J_yz^T F with M = diag(m11, a3) (balanced: g = 0)."""
    a = ex2_coefficients(p)
    m = ex2_inertia(a, q)
    s1, c1, s2, c2 = math.sin(q[0]), math.cos(q[0]), math.sin(q[1]), math.cos(q[1])
    l2 = p["l2"]
    j = [[l2 * c1 * c2, -l2 * s1 * s2], [0.0, -l2 * c2]]
    w = [1.0 / m[0][0], 1.0 / m[1][1]]
    lam = [[sum(j[r][k] * w[k] * j[c][k] for k in range(2)) for c in range(2)] for r in range(2)]
    return [lam[0][0] * force[0] + lam[0][1] * force[1], lam[1][0] * force[0] + lam[1][1] * force[1]]

def ex2(method, p):
    par = p["parameters"]
    a = ex2_coefficients(par)
    g0 = par["g0"]
    if method == "coefficients":
        return a
    if method == "regressor":
        return ex2_regressor(g0, p["q"], p["dq"], p["ddq"])
    if method == "inertia_matrix":
        return ex2_inertia(a, p["q"])
    if method == "velocity_terms":
        return matvec(ex2_factorization(a, p["q"], p["dq"]), p["dq"])
    if method == "factorization":
        return ex2_factorization(a, p["q"], p["dq"])
    if method == "gravity_terms":
        return ex2_gravity(a, g0, p["q"])
    if method == "desired_torque":
        t = p["t"]
        return matvec(ex2_regressor(g0, [2.0 * t, math.pi / 4.0], [2.0, 0.0], [0.0, 0.0]), a)
    if method == "equilibria":
        return ex2_equilibria(a)
    if method == "balancing":
        # r_c2x = -l2 and r_c1x = r_c1z = 0 make a4 = a5 = a6 = 0: g = 0 for every q.
        return dict(par, rc2x=-par["l2"], rc1=[0.0, par["rc1"][1], 0.0])
    if method == "tip_acceleration":
        return ex2_tip_acceleration(par, p["q"], p["force"])
    return None

# ---------------------------------------------------------------- the protocol

def handle(method, p):
    group, _, name = method.partition(".")
    if group == "redundancy":
        if name == "end_effector_position":
            return frames(chain_of(p["chain"]), p["q"])[-1][1]
        if name == "end_effector_jacobian":
            return jacobian(chain_of(p["chain"]), p["q"])
        if name == "pseudoinverse":
            return pinv(p["j"])
        if name == "projected_gradient":
            return projected_gradient(p["j"], p["v"], p["alpha"], p["grad"])
        if name == "task_priority":
            return task_priority(p["j1"], p["v1"], p["j2"], p["v2"])
        if name == "clearance":
            return clearance(chain_of(p["chain"]), p["q"], p["obstacle"]["center"], p["obstacle"]["radius"])
    if group == "dynamics":
        links, gravity = robot_of(p["robot"])
        if name == "inverse_dynamics":
            return newton_euler(links, gravity, p["q"], p["dq"], p["ddq"], p["gravity"], p["wrench"])
        if name == "inertia_matrix":
            return inertia_matrix(links, p["q"])
        if name == "velocity_terms":
            return velocity_terms(links, p["q"], p["dq"])
        if name == "gravity_terms":
            return gravity_terms(links, gravity, p["q"])
        if name == "factorization":
            return factorization(links, p["q"], p["dq"])
        if name == "jacobian":
            return jacobian(links, p["q"])
        if name == "energy":
            return energy(links, gravity, p["q"], p["dq"])
    if group == "ex2":
        return ex2(name, p)
    if group == "energy":
        if name == "fastest_energy_decrease":
            # E' = dq^T tau is smallest at tau_j = -T_j sign(dq_j) (any tau_j for dq_j = 0).
            return [-t * sign(v) for t, v in zip(p["bounds"], p["dq"])]
        if name == "energy_decrease_at_rest":
            # At rest E'' = tau^T M^-1 tau - g^T M^-1 tau is smallest at tau = g/2.
            links, gravity = robot_of(p["robot"])
            return [0.5 * x for x in gravity_terms(links, gravity, p["q"])]
    return None

def main():
    for line in sys.stdin:
        if not line.strip():
            continue
        request = json.loads(line)
        reply = {"jsonrpc": "2.0", "id": request.get("id")}
        try:
            result = handle(request["method"], request["params"])
            if result is None:
                reply["error"] = {"code": -32601, "message": "not implemented: " + request["method"]}
            else:
                reply["result"] = result
        except Exception as e:  # report it, keep serving
            traceback.print_exc(file=sys.stderr)
            reply["error"] = {"code": -32000, "message": "%s: %s" % (type(e).__name__, e)}
        sys.stdout.write(json.dumps(reply) + "\n")
        sys.stdout.flush()

if __name__ == "__main__":
    main()
