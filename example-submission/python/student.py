#!/usr/bin/env python3
"""A student's submission in Python (standard library only), graded over the process protocol:

    cargo run --release -- grade --cmd "python3 example-submission/python/student.py"

It speaks JSON-RPC 2.0, one JSON object per line on stdin/stdout (fixtures/protocol.schema.json).
Like a real hand-in it is partly right. Its mistakes, on purpose:

1. pseudoinverse as J^T (J J^T)^-1: singular for a rank-deficient J (and wild near it);
2. task priority with P1 J2# instead of (J2 P1)#;
3. the end-effector wrench with the wrong sign (the force applied *to* the robot);
4. at rest, tau = g ("cancel gravity") instead of g/2;
and it skips the clearance, the factorization S, the energy and all of Exercise 2
(unknown methods are answered -32601, "not implemented").
"""
import json
import math
import sys
import traceback

# ---------------------------------------------------------------- small linear algebra

def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(len(b))) for j in range(len(b[0]))] for i in range(len(a))]

def transpose(a):
    return [list(r) for r in zip(*a)]

def matvec(a, x):
    return [sum(r[k] * x[k] for k in range(len(x))) for r in a]

def solve(a, b):
    """Solves A X = B (B a matrix) by Gaussian elimination with partial pivoting."""
    n = len(a)
    m = [list(a[i]) + list(b[i]) for i in range(n)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(m[r][c]))
        if abs(m[p][c]) < 1e-12:
            raise ValueError("singular matrix")
        m[c], m[p] = m[p], m[c]
        for r in range(n):
            if r != c:
                f = m[r][c] / m[c][c]
                m[r] = [x - f * y for x, y in zip(m[r], m[c])]
    return [[x / m[i][i] for x in m[i][n:]] for i in range(n)]

def pinv(j):
    rows, cols = len(j), len(j[0])
    jt = transpose(j)
    if rows <= cols:
        return transpose(solve(matmul(j, jt), j))  # J^T (J J^T)^-1
    return solve(matmul(jt, j), jt)  # (J^T J)^-1 J^T

def identity(n):
    return [[1.0 if i == k else 0.0 for k in range(n)] for i in range(n)]

def sub(a, b):
    return [[x - y for x, y in zip(ra, rb)] for ra, rb in zip(a, b)]

# ---------------------------------------------------------------- 3-vectors

def add3(*vs):
    return [sum(v[i] for v in vs) for i in range(3)]

def scale3(k, v):
    return [k * x for x in v]

def minus3(a, b):
    return [a[i] - b[i] for i in range(3)]

def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]

def dot(a, b):
    return sum(x * y for x, y in zip(a, b))

def rot(r, v):
    return [dot(row, v) for row in r]

# ---------------------------------------------------------------- kinematics (standard DH)

def frames(links, q):
    """[(R_i, o_i)] for frames 0..n: T_i = Rz(theta) Tz(d) Tx(a) Rx(alpha)."""
    r = identity(3)
    o = [0.0, 0.0, 0.0]
    out = [(r, o)]
    for link, qi in zip(links, q):
        theta = link.get("theta", 0.0) + (qi if link["type"] == "R" else 0.0)
        d = link.get("d", 0.0) + (qi if link["type"] == "P" else 0.0)
        ct, st = math.cos(theta), math.sin(theta)
        ca, sa = math.cos(link["alpha"]), math.sin(link["alpha"])
        a = link["a"]
        local = [[ct, -st * ca, st * sa], [st, ct * ca, -ct * sa], [0.0, sa, ca]]
        o = add3(o, rot(r, [a * ct, a * st, d]))
        r = matmul(r, local)
        out.append((r, o))
    return out

def jacobian(links, q):
    f = frames(links, q)
    on = f[-1][1]
    cols = []
    for i, link in enumerate(links):
        z = [row[2] for row in f[i][0]]
        if link["type"] == "R":
            cols.append(cross(z, minus3(on, f[i][1])) + z)
        else:
            cols.append(z + [0.0, 0.0, 0.0])
    return transpose(cols)

# ---------------------------------------------------------------- dynamics (Newton-Euler, base frame)

def newton_euler(robot, q, dq, ddq, gravity, wrench):
    links = robot["links"]
    n = len(links)
    f = frames(links, q)
    w, dw = [0.0] * 3, [0.0] * 3
    acc = scale3(-1.0, robot["gravity"]) if gravity else [0.0] * 3
    state = []
    for i, link in enumerate(links):
        z = [row[2] for row in f[i][0]]
        r = minus3(f[i + 1][1], f[i][1])
        if link["type"] == "R":
            w_new = add3(w, scale3(dq[i], z))
            dw = add3(dw, scale3(ddq[i], z), cross(w, scale3(dq[i], z)))
            w = w_new
            acc = add3(acc, cross(dw, r), cross(w, cross(w, r)))
        else:
            acc = add3(acc, scale3(ddq[i], z), scale3(2.0 * dq[i], cross(w, z)), cross(dw, r), cross(w, cross(w, r)))
        rc = rot(f[i + 1][0], link["com"])
        a_c = add3(acc, cross(dw, rc), cross(w, cross(w, rc)))
        ri = f[i + 1][0]
        inertia = matmul(matmul(ri, link["inertia"]), transpose(ri))
        state.append((z, r, rc, a_c, list(w), list(dw), inertia))
    # The wrench at the tip. (Mistake 3: the force the environment applies to the robot.)
    force = [-x for x in wrench[:3]] if wrench else [0.0] * 3
    moment = [-x for x in wrench[3:]] if wrench else [0.0] * 3
    tau = [0.0] * n
    for i in reversed(range(n)):
        link = links[i]
        z, r, rc, a_c, wi, dwi, inertia = state[i]
        m = link["mass"]
        f_next, n_next = force, moment
        force = add3(f_next, scale3(m, a_c))
        moment = add3(n_next, cross(r, f_next), cross(add3(r, rc), scale3(m, a_c)), rot(inertia, dwi), cross(wi, rot(inertia, wi)))
        tau[i] = dot(moment, z) if link["type"] == "R" else dot(force, z)
    return tau

def inertia_matrix(robot, q):
    n = len(q)
    cols = [newton_euler(robot, q, [0.0] * n, [1.0 if k == j else 0.0 for k in range(n)], False, None) for j in range(n)]
    return transpose(cols)

def gravity_terms(robot, q):
    n = len(q)
    return newton_euler(robot, q, [0.0] * n, [0.0] * n, True, None)

def sign(x):
    return (x > 0) - (x < 0)

# ---------------------------------------------------------------- the protocol

def handle(method, p):
    if method == "redundancy.end_effector_position":
        return frames(p["chain"], p["q"])[-1][1]
    if method in ("redundancy.end_effector_jacobian", "dynamics.jacobian"):
        links = p["chain"] if "chain" in p else p["robot"]["links"]
        return jacobian(links, p["q"])
    if method == "redundancy.pseudoinverse":
        return pinv(p["j"])  # Mistake 1.
    if method == "redundancy.projected_gradient":
        j, n = p["j"], len(p["j"][0])
        jp = pinv(j)
        null = sub(identity(n), matmul(jp, j))
        return [x + p["alpha"] * y for x, y in zip(matvec(jp, p["v"]), matvec(null, p["grad"]))]
    if method == "redundancy.task_priority":
        j1, j2 = p["j1"], p["j2"]
        n = len(j1[0])
        j1p = pinv(j1)
        q1 = matvec(j1p, p["v1"])
        p1 = sub(identity(n), matmul(j1p, j1))
        residual = [a - b for a, b in zip(p["v2"], matvec(j2, q1))]
        return [a + b for a, b in zip(q1, matvec(p1, matvec(pinv(j2), residual)))]  # Mistake 2.
    if method == "dynamics.inverse_dynamics":
        return newton_euler(p["robot"], p["q"], p["dq"], p["ddq"], p["gravity"], p["wrench"])
    if method == "dynamics.inertia_matrix":
        return inertia_matrix(p["robot"], p["q"])
    if method == "dynamics.velocity_terms":
        n = len(p["q"])
        return newton_euler(p["robot"], p["q"], p["dq"], [0.0] * n, False, None)
    if method == "dynamics.gravity_terms":
        return gravity_terms(p["robot"], p["q"])
    if method == "energy.fastest_energy_decrease":
        return [-t * sign(v) for t, v in zip(p["bounds"], p["dq"])]
    if method == "energy.energy_decrease_at_rest":
        return gravity_terms(p["robot"], p["q"])  # Mistake 4: g, not g/2.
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
