"""The network: its equations against Lagrange's, its checks, and a worked extension.

Each shipped network is derived here a second time, independently of
``lra_lib.elements.network``: its kinetic energy T, potential energy V and Rayleigh
dissipation function D are written out by hand with SymPy, and the equations
of motion follow from Lagrange's equations

    d/dt dL/dq' - dL/dq + dD/dq' = Q,    L = T - V,

with the actuator's virtual work f (x_housing - x_moving) as the generalised
force. For the coil, the charge q_e is one more coordinate, with magnetic
energy L_e q_e'^2 / 2, the coupling Bl q_e' (x_h - x_m) in L, the resistance's
R_e q_e'^2 / 2 in D and the voltage as its generalised force.
"""
import sys

import numpy as np
import pytest
import sympy as sp

from lra_lib import Body, Damper, LRAParameters, Spring, drives, energy_ledger, networks
from lra_lib.elements.network import Actuator, Coil, Connection, Network, RigidBody
from lra_lib.analysis.simulate import simulate

P = LRAParameters(zeta=0.07, m2=0.2, n_contact=3, k_skin=450.0, b_skin=1.2, m_skin=6e-5,
                  r_e=11.0, l_e=8e-5, bl=1.4, m_adapter=0.007, k_adapter=5200.0,
                  b_adapter=0.08)
NAMES = ["draft", "kelvin_voigt", "hand", "jig", "adapter", "kelvin_voigt_adapter"]


def _lagrangian_model(name):
    """(coordinates, T, V, D, moving, housing) written out for each shipped network."""
    p = P
    k1, b1, m1 = p.k1, p.b1, p.m1
    if name == "draft":
        x = sp.symbols("x_lra x_case x_skin")
        t = sp.Symbol("t")
        q = [sp.Function(s.name)(t) for s in x]
        d = [qi.diff(t) for qi in q]
        T = (m1 * d[0]**2 + p.m2 * d[1]**2 + p.m3 * d[2]**2) / 2
        V = (k1 * (q[0] - q[1])**2 + p.k2 * (q[1] - q[2])**2) / 2
        D = (b1 * (d[0] - d[1])**2 + p.b3 * d[2]**2) / 2
        return t, q, T, V, D, q[0], q[1]
    if name == "kelvin_voigt":
        t = sp.Symbol("t")
        q = [sp.Function(s)(t) for s in ("x_lra", "x_case")]
        d = [qi.diff(t) for qi in q]
        T = (m1 * d[0]**2 + (p.m2 + p.m3) * d[1]**2) / 2
        V = (k1 * (q[0] - q[1])**2 + p.k2 * q[1]**2) / 2
        D = (b1 * (d[0] - d[1])**2 + p.b3 * d[1]**2) / 2
        return t, q, T, V, D, q[0], q[1]
    if name == "hand":
        t = sp.Symbol("t")
        q = [sp.Function(s)(t) for s in ("x_lra", "x_case", "x_skin", "x_hand")]
        d = [qi.diff(t) for qi in q]
        T = (m1 * d[0]**2 + p.m2 * d[1]**2 + p.m3 * d[2]**2 + p.m_hand * d[3]**2) / 2
        V = (k1 * (q[0] - q[1])**2 + p.k2 * (q[1] - q[2])**2 + p.k_hand * q[3]**2) / 2
        D = (b1 * (d[0] - d[1])**2 + p.b3 * (d[2] - d[3])**2 + p.b_hand * d[3]**2) / 2
        return t, q, T, V, D, q[0], q[1]
    if name == "adapter":
        t = sp.Symbol("t")
        q = [sp.Function(s)(t) for s in ("x_lra", "x_case", "x_adapter", "x_skin")]
        d = [qi.diff(t) for qi in q]
        T = (m1 * d[0]**2 + p.m2 * d[1]**2 + p.m_adapter * d[2]**2 + p.m3 * d[3]**2) / 2
        V = (k1 * (q[0] - q[1])**2 + p.k_adapter * (q[1] - q[2])**2
             + p.k2 * (q[2] - q[3])**2) / 2
        D = (b1 * (d[0] - d[1])**2 + p.b_adapter * (d[1] - d[2])**2 + p.b3 * d[3]**2) / 2
        return t, q, T, V, D, q[0], q[1]
    if name == "kelvin_voigt_adapter":
        t = sp.Symbol("t")
        q = [sp.Function(s)(t) for s in ("x_lra", "x_case", "x_adapter")]
        d = [qi.diff(t) for qi in q]
        T = (m1 * d[0]**2 + p.m2 * d[1]**2 + (p.m_adapter + p.m3) * d[2]**2) / 2
        V = (k1 * (q[0] - q[1])**2 + p.k_adapter * (q[1] - q[2])**2 + p.k2 * q[2]**2) / 2
        D = (b1 * (d[0] - d[1])**2 + p.b_adapter * (d[1] - d[2])**2 + p.b3 * d[2]**2) / 2
        return t, q, T, V, D, q[0], q[1]
    if name == "jig":
        # the block translates (x_block) and turns (theta_block); the LRA's housing
        # and the accelerometer are at lever arm d, the foam's two halves at +-r
        t = sp.Symbol("t")
        q = [sp.Function(s)(t) for s in ("x_lra", "x_block", "theta_block")]
        d = [qi.diff(t) for qi in q]
        arm, r = p.jig_arm, p.foam_arm
        inertia = p.m_jig * (p.jig_length**2 + p.jig_thickness**2) / 12
        housing = q[1] + arm * q[2]
        T = (m1 * d[0]**2 + p.m_jig * d[1]**2 + inertia * d[2]**2) / 2
        V = (k1 * (q[0] - housing)**2 + p.k_foam / 2 * (q[1] + r * q[2])**2
             + p.k_foam / 2 * (q[1] - r * q[2])**2) / 2
        D = (b1 * (d[0] - housing.diff(t))**2 + p.b_foam / 2 * (d[1] + r * d[2])**2
             + p.b_foam / 2 * (d[1] - r * d[2])**2) / 2
        return t, q, T, V, D, q[0], housing
    raise KeyError(name)


def _first_order(name, drive):
    """A and B of the network from Lagrange's equations, by SymPy."""
    t, q, T, V, D, mv, hs = _lagrangian_model(name)
    u = sp.Symbol("u")
    coords = list(q)
    L = T - V
    work = None
    if drive == "voltage":
        qe = sp.Function("q_e")(t)
        coords.append(qe)
        L = L + P.l_e * qe.diff(t)**2 / 2 + P.bl * qe.diff(t) * (hs - mv)
        D = D + P.r_e * qe.diff(t)**2 / 2
        forces = [0] * len(q) + [u]
    else:
        gain = 1.0 if drive == "force" else P.bl
        work = gain * u * (hs - mv)
        forces = [sp.diff(work, qi) for qi in q]
    eqs = [sp.diff(sp.diff(L, c.diff(t)), t) - sp.diff(L, c) + sp.diff(D, c.diff(t)) - f
           for c, f in zip(coords, forces)]
    # plain symbols for positions, velocities and accelerations
    pos = sp.symbols(f"p0:{len(q)}")
    vel = sp.symbols(f"v0:{len(coords)}")
    acc = sp.symbols(f"a0:{len(coords)}")
    subs = {}
    for k, c in enumerate(coords):
        subs[c.diff(t, 2)] = acc[k]
        subs[c.diff(t)] = vel[k]
        if k < len(q):
            subs[c] = pos[k]
    eqs = [sp.expand(e.subs(subs)) for e in eqs]
    if drive == "voltage":
        # the charge itself does not appear; its rate is the current state
        solved = sp.solve(eqs, acc[:len(q)] + (acc[-1],), dict=True)[0]
        states = [s for k in range(len(q)) for s in (pos[k], vel[k])] + [vel[-1]]
        rates = [r for k in range(len(q)) for r in (vel[k], solved[acc[k]])] + [solved[acc[-1]]]
    else:
        solved = sp.solve(eqs, acc, dict=True)[0]
        states = [s for k in range(len(q)) for s in (pos[k], vel[k])]
        rates = [r for k in range(len(q)) for r in (vel[k], solved[acc[k]])]
    a = np.array([[float(sp.diff(r, s)) for s in states] for r in rates])
    b = np.array([[float(sp.diff(r, u))] for r in rates])
    return a, b


@pytest.mark.slow
@pytest.mark.parametrize("drive", ["force", "current", "voltage"])
@pytest.mark.parametrize("name", NAMES)
def test_equations_equal_lagranges(name, drive):
    a, b = _first_order(name, drive)
    system = networks.build(name, P).system(drive)
    np.testing.assert_allclose(system.a, a, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(system.b, b, rtol=1e-12, atol=1e-12)


@pytest.mark.slow
@pytest.mark.parametrize("name", NAMES)
def test_second_order_matrices(name):
    net = networks.build(name, P)
    t, q, T, V, D, mv, hs = _lagrangian_model(name)
    dq = [qi.diff(t) for qi in q]
    hess = lambda f, xs: np.array([[float(sp.diff(f, i, j)) for j in xs] for i in xs])  # noqa
    np.testing.assert_allclose(net.mass_matrix(), hess(T, dq), rtol=1e-14)
    np.testing.assert_allclose(net.stiffness_matrix(), hess(V, q), rtol=1e-14)
    np.testing.assert_allclose(net.damping_matrix(), hess(D, dq), rtol=1e-14)
    m, k = net.mass_matrix(), net.stiffness_matrix()
    assert np.all(np.linalg.eigvalsh(m) > 0)
    np.testing.assert_array_equal(k, k.T)


def _places(net, w):
    """Displacement and velocity of every place of a network on a state vector:
    a body's states in order (a rigid body's rotation after its translation), a
    point of a rigid body at lever arm d moving x + d theta."""
    x, v, k = {None: 0.0}, {None: 0.0}, 0
    for b in net.bodies:
        x[b.name], v[b.name] = w[k], w[k + 1]
        k += 2
        if isinstance(b, RigidBody):
            x[b.name, "theta"], v[b.name, "theta"] = w[k], w[k + 1]
            k += 2
            for point, arm in b.points:
                x[f"{b.name}.{point}"] = x[b.name] + arm * x[b.name, "theta"]
                v[f"{b.name}.{point}"] = v[b.name] + arm * v[b.name, "theta"]
    return x, v


@pytest.mark.parametrize("name", NAMES)
def test_every_flow_is_its_power(name):
    # Each named flow, evaluated on a random state, equals its power written
    # out by hand from the element's force and velocity.
    rng = np.random.default_rng(3)
    net = networks.build(name, P).with_drive("current")
    system = net.system()
    w = rng.standard_normal(system.n_states + 2)
    x, v = _places(net, w)
    i, di = w[-2], w[-1]
    force = P.bl * i
    expected = {"source": force * (v["lra"] - v[net.actuator.housing]) * -1,
                "copper_loss": P.r_e * i**2}
    expected["supply"] = i * (P.r_e * i + P.l_e * di + P.bl * (v[net.actuator.housing] - v["lra"]))
    for d in net.dampers:
        expected[d.name] = d.damping * (v[d.a] - v[d.b]) ** 2
    for name_, value in expected.items():
        got = float(system.flows[name_].quadratic(w))
        assert got == pytest.approx(value, rel=1e-12), name_
    kinetic = sum(0.5 * b.mass * v[b.name] ** 2 for b in net.bodies)
    kinetic += sum(0.5 * b.inertia * v[b.name, "theta"] ** 2
                   for b in net.bodies if isinstance(b, RigidBody))
    potential = sum(0.5 * s.stiffness * (x[s.a] - x[s.b]) ** 2 for s in net.springs)
    stores = sum(float(t.quadratic(w)) for k, t in system.stores.items() if k != "magnetic")
    assert stores == pytest.approx(kinetic + potential, rel=1e-12)


@pytest.mark.parametrize("name", [n for n in NAMES if n != "jig"])
def test_skin_input_force_is_the_skins_push(name):
    # The connection's force signal times the contact's velocity is the
    # connection's power flow, at every state.
    rng = np.random.default_rng(5)
    system = networks.build(name, P).system()
    contact = "adapter" if "adapter" in name else "case"
    for _ in range(3):
        w = rng.standard_normal(system.n_states + 2)
        force = float(system.signals["skin_input_force"].linear(w))
        velocity = float(system.signals[f"v_{contact}"].linear(w))
        assert force * velocity == pytest.approx(float(system.flows["skin_input"].quadratic(w)),
                                                 rel=1e-12)


@pytest.mark.parametrize("kwargs, match", [
    (dict(bodies=()), "at least one body"),
    (dict(bodies=(Body("a", 1.0), Body("a", 2.0))), "body name 'a' is used twice"),
    (dict(springs=(Spring("k", "a", "c", 1.0),)), "joins 'c', which is not a body"),
    (dict(springs=(Spring("k", "a", "a", 1.0),)), "must join a body to another body"),
    (dict(actuator=Actuator("a", "a")), "two bodies"),
    (dict(drive="voltage"), "has no coil: a voltage drive needs one"),
    (dict(drive="pressure"), "drive must be one of force, current, voltage"),
    (dict(skin=("nothing",)), "skin names 'nothing', which is not a damper"),
    (dict(dampers=(Damper("source", "a", None, 1.0),)), "flow name 'source' is used twice"),
    (dict(connections=(Connection("c", "a", ("k",)),)), "'k' is not an element attached"),
    (dict(dampers=(Damper("d", "a", None, 1.0),), skin=("d", "d")),
     "skin flow name 'd' is used twice"),
    (dict(dampers=(Damper("d", "a", None, 1.0),), connections=(Connection("c", "a", ("d", "d")),)),
     "element of connection 'c' name 'd' is used twice"),
    (dict(connections=(Connection("c", "a", (["d"],)),)), "is not an element attached"),
])
def test_bad_networks(kwargs, match):
    base = dict(name="t", bodies=(Body("a", 1.0), Body("b", 2.0)), actuator=Actuator("a", "b"))
    base.update(kwargs)
    with pytest.raises(ValueError, match=match):
        Network(**base)


@pytest.mark.parametrize("element, match", [
    (lambda: Body("m", -1.0), "mass of body 'm' must be > 0"),
    (lambda: Spring("k", "a", None, np.nan), "stiffness of spring 'k' must be finite"),
    (lambda: Damper("c", "a", None, -1.0), "damping of damper 'c' must be >= 0"),
    (lambda: Coil(0.0, 1e-4, 1.0), "coil resistance must be > 0"),
])
def test_bad_elements(element, match):
    with pytest.raises(ValueError, match=match):
        element()


def test_a_fifth_body_in_a_few_lines():
    # The README's extension example: the hand network (four bodies) with the
    # forearm behind the hand, joined by the wrist.
    arm = networks.hand().extended(
        Body("arm", 1.5, "the forearm"),
        Spring("wrist", "hand", "arm", 2.0e4, "the wrist's stiffness"),
        Damper("wrist_damper", "hand", "arm", 30.0, "the wrist's damping"),
        Spring("shoulder", "arm", None, 5.0e3), name="arm")
    system = arm.system()
    assert system.n_states == 10 and "wrist_damper" in system.losses
    t = drives.time_grid(0.5)
    led = energy_ledger(simulate(system, t, drives.sine(t, 150.0)))
    assert led.relative_residual < 1e-9
    assert led["wrist_damper"] > 0
    # the wrist changes the hand's motion, so the result is not the four-body one's
    four = energy_ledger(simulate(networks.hand().system(), t, drives.sine(t, 150.0)))
    assert led["hand_damper"] != pytest.approx(four["hand_damper"], rel=1e-3)


def test_batched_network_equals_single_networks():
    zetas = np.array([0.01, 0.3])
    batch = networks.draft(P.batch(zeta=zetas)).system()
    assert batch.batch_shape == (2,)
    for k, z in enumerate(zetas):
        single = networks.draft(P.replace(zeta=float(z))).system()
        np.testing.assert_allclose(batch.a[k], single.a, rtol=1e-15)
        np.testing.assert_allclose(batch.flow_matrices()[k], single.flow_matrices(), rtol=1e-15)
        np.testing.assert_allclose(batch.select(k).a, single.a, rtol=1e-15)
    with pytest.raises(ValueError, match="needs one system"):
        batch.to_control()


# ------------------------------------------------------------ rigid bodies
def _plate_network(drive="force"):
    """A rigid plate (points a and b) between an LRA and a finger: the actuator and
    the LRA's spring at point a, a spring from point b to the finger, a damper
    from b to the ground, and a spring from the plate's centre to the ground."""
    plate = RigidBody("plate", 0.08, 6e-5, {"a": 0.02, "b": -0.03})
    return Network(
        "plate", (Body("lra", 0.004), plate, Body("finger", 0.002)),
        Actuator("lra", "plate.a", 5e-4),
        springs=(Spring("k1", "lra", "plate.a", 3500.0), Spring("kf", "plate.b", "finger", 900.0),
                 Spring("mount", "plate", None, 300.0)),
        dampers=(Damper("b1", "lra", "plate.a", 0.08), Damper("bf", "finger", None, 2.0),
                 Damper("bb", "plate.b", None, 0.4)),
        coil=Coil(P.r_e, P.l_e, P.bl), drive=drive,
        connections=(Connection("finger_input", "plate.b", ("kf",)),),
        skin=("bf",), skin_motion="finger")


def _plate_lagrangian():
    """(t, q, T, V, D, x_moving, x_housing) of :func:`_plate_network`, by hand."""
    t = sp.Symbol("t")
    q = [sp.Function(s)(t) for s in ("x_lra", "x_plate", "theta_plate", "x_finger")]
    d = [qi.diff(t) for qi in q]
    xa, xb = q[1] + 0.02 * q[2], q[1] - 0.03 * q[2]
    T = (0.004 * d[0]**2 + 0.08 * d[1]**2 + 6e-5 * d[2]**2 + 0.002 * d[3]**2) / 2
    V = (3500.0 * (q[0] - xa)**2 + 900.0 * (xb - q[3])**2 + 300.0 * q[1]**2) / 2
    D = (0.08 * (d[0] - xa.diff(t))**2 + 2.0 * d[3]**2 + 0.4 * xb.diff(t)**2) / 2
    return t, q, T, V, D, q[0], xa


@pytest.mark.slow
@pytest.mark.parametrize("drive", ["force", "current", "voltage"])
def test_a_rigid_body_network_equals_lagranges(drive, monkeypatch):
    monkeypatch.setattr(sys.modules[__name__], "_lagrangian_model",
                        lambda name: _plate_lagrangian())
    a, b = _first_order("plate", drive)
    system = _plate_network(drive).system()
    assert system.states[:8] == ("x_lra", "v_lra", "x_plate", "v_plate", "theta_plate",
                                 "omega_plate", "x_finger", "v_finger")
    np.testing.assert_allclose(system.a, a, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(system.b, b, rtol=1e-12, atol=1e-12)


def test_a_rigid_bodys_flows_stores_and_signals():
    rng = np.random.default_rng(11)
    net = _plate_network("current")
    system = net.system()
    w = rng.standard_normal(system.n_states + 2)
    x, v = _places(net, w)
    # its rotation stores 1/2 I omega^2, the power at a point is force x the point's velocity
    assert float(system.stores["rotational_plate"].quadratic(w)) == pytest.approx(
        0.5 * 6e-5 * v["plate", "theta"] ** 2, rel=1e-12)
    assert float(system.flows["bb"].quadratic(w)) == pytest.approx(0.4 * v["plate.b"] ** 2,
                                                                    rel=1e-12)
    push = 900.0 * (x["plate.b"] - x["finger"])
    assert float(system.flows["finger_input"].quadratic(w)) == pytest.approx(
        push * v["plate.b"], rel=1e-12)
    assert float(system.signals["finger_input_force"].linear(w)) == pytest.approx(push,
                                                                               rel=1e-12)
    force = P.bl * w[-2]
    assert float(system.flows["source_to_plate"].quadratic(w)) == pytest.approx(
        force * v["plate.a"], rel=1e-12)
    assert float(system.signals["x_plate_b"].linear(w)) == pytest.approx(x["plate.b"],
                                                                       rel=1e-12)
    assert float(system.signals["stroke"].linear(w)) == pytest.approx(x["lra"] - x["plate.a"],
                                                                    rel=1e-12)
    # a point's acceleration is the centre's plus the arm times the angular one
    acc = system.signals
    np.testing.assert_allclose(
        acc["a_plate_b"].linear(w),
        acc["a_plate"].linear(w) - 0.03 * acc["alpha_plate"].linear(w), rtol=1e-12)
    assert net.values()["plate.i"] == 6e-5
    assert float(net.with_values({"plate.i": 1e-4}).values()["plate.i"]) == 1e-4
    t = drives.time_grid(0.2, 2e-5)
    led = energy_ledger(simulate(net.system("voltage"), t, drives.sine(t, 170.0)))
    assert led.relative_residual < 1e-10 and led["bb"] > 0


@pytest.mark.parametrize("kwargs, match", [
    (dict(springs=(Spring("k", "plate.c", None, 1.0),)), "joins 'plate.c', which is not a body"),
    (dict(springs=(Spring("k", "plate.a", "plate.b", 1.0),)), "must join a body to another"),
    (dict(actuator=Actuator("plate.a", "plate.b")), "two bodies"),
    (dict(actuator=Actuator("lra", "lra.a")), "not a body or a rigid body's point"),
    (dict(touched="plate.z"), "touched 'plate.z' is not a body"),
    (dict(bodies=(Body("lra", 1.0), Body("plate.top", 1.0))), "without '.'"),
])
def test_bad_rigid_networks(kwargs, match):
    base = dict(name="t", bodies=(Body("lra", 1.0), RigidBody("plate", 1.0, 1e-3,
                                                              {"a": 0.01, "b": -0.01})),
                actuator=Actuator("lra", "plate.a"))
    base.update(kwargs)
    with pytest.raises(ValueError, match=match):
        Network(**base)


@pytest.mark.parametrize("element, match", [
    (lambda: RigidBody("p", 1.0, 0.0, {"a": 0.1}), "inertia of body 'p' must be > 0"),
    (lambda: RigidBody("p", 1.0, 1e-3, {"a b": 0.1}), "must be named by an identifier"),
    (lambda: RigidBody("p", 1.0, 1e-3, {"a": np.inf}), "lever arm of point p.a must be finite"),
    (lambda: RigidBody("p", 1.0, 1e-3, (("a", 0.1), ("a", 0.2))), "used twice"),
])
def test_bad_rigid_bodies(element, match):
    with pytest.raises(ValueError, match=match):
        element()


def test_the_rocking_jig_is_the_jig_when_nothing_rocks_it():
    from lra_lib.analysis.actuators import actuator
    from lra_lib.analysis.steady import steady_state

    p = actuator("g1040003d", LRAParameters())
    f = np.linspace(100.0, 240.0, 15)
    flat = steady_state(networks.jig(p).system(), f, 1.0)
    rocking = steady_state(networks.jig_rocking(p).system(), f, 1.0)
    for signal in ("a_block_sensor", "current", "stroke"):
        np.testing.assert_allclose(rocking.amplitude(signal), flat.amplitude(signal), rtol=1e-9)


@pytest.mark.parametrize("h_lra, h_sensor", [(0.0075, -0.0075), (0.0075, 0.0075), (-0.005, 0.0)])
def test_a_rocking_block_against_the_rigid_bodys_closed_form(h_lra, h_sensor):
    # far above the foam's modes the block is free: a force F at the LRA's point gives
    # each point the acceleration F (1/M + d_f d_p / I + h_f h_p / I_rock)
    from lra_lib.analysis.actuators import actuator
    from lra_lib.analysis.steady import steady_state

    p = actuator("g1040003d", LRAParameters()).replace(
        lra_height=h_lra, sensor_height=h_sensor, k_foam=1e-3, b_foam=0.0)
    net = networks.jig_rocking(p)
    s = steady_state(net.system("force"), 2000.0, 1.0)
    d = p.jig_arm
    at_lra = 1 / p.m_jig + d * d / p.i_jig + h_lra * h_lra / p.i_rock
    at_sensor = 1 / p.m_jig + d * d / p.i_jig + h_lra * h_sensor / p.i_rock
    ratio = s.amplitude("a_block_sensor") / s.amplitude("a_block_lra")
    assert float(ratio) == pytest.approx(at_sensor / at_lra, rel=1e-5)
    assert float(net.effective_mass("block.lra")) == pytest.approx(1 / at_lra, rel=1e-12)
    # the balance closes with the rocking's store
    assert "rocking_block" in net.system().stores
    assert abs(float(s.residual)) < 1e-9 * float(s["source"])


def test_rocking_refusals():
    from lra_lib.elements.network import RigidBody

    with pytest.raises(ValueError, match="heights but no rocking_inertia"):
        RigidBody("b", 0.1, 1e-4, {"p": 0.01}, heights={"p": 0.01})
    with pytest.raises(ValueError, match="not one of its points"):
        RigidBody("b", 0.1, 1e-4, {"p": 0.01}, rocking_inertia=1e-5, heights={"q": 0.01})
    with pytest.raises(ValueError, match="rocking inertia"):
        RigidBody("b", 0.1, 1e-4, {"p": 0.01}, rocking_inertia=-1.0)
    # the plain jig has no heights to set
    with pytest.raises(ValueError, match="lra_height"):
        networks.resolve("jig").settings({"lra_height": 0.01})


ROCKED = P.replace(lra_height=0.006, sensor_height=-0.004)


def _rocking_jig_lagrangian():
    """(t, q, T, V, D, x_moving, x_housing) of the rocking jig at :data:`ROCKED`, by hand:
    the block translates, turns (theta) and rocks (phi); a point at lever arm d and
    height h moves x + d theta + h phi; four quarters of the foam at (+-r, +-c)."""
    p = ROCKED
    t = sp.Symbol("t")
    q = [sp.Function(s)(t) for s in ("x_lra", "x_block", "theta_block", "phi_block")]
    d = [qi.diff(t) for qi in q]
    r, c = p.foam_arm, p.jig_height / np.sqrt(12)
    housing = q[1] + p.jig_arm * q[2] + p.lra_height * q[3]
    supports = [q[1] + sr * r * q[2] + sc * c * q[3] for sr in (1, -1) for sc in (1, -1)]
    T = (p.m1 * d[0]**2 + p.m_jig * d[1]**2 + p.i_jig * d[2]**2 + p.i_rock * d[3]**2) / 2
    V = (p.k1 * (q[0] - housing)**2 + sum(p.k_foam / 4 * s**2 for s in supports)) / 2
    D = (p.b1 * (d[0] - housing.diff(t))**2
         + sum(p.b_foam / 4 * s.diff(t)**2 for s in supports)) / 2
    return t, q, T, V, D, q[0], housing


@pytest.mark.parametrize("drive", ["force", "voltage"])
@pytest.mark.slow
def test_the_rocking_jig_equals_lagranges(drive, monkeypatch):
    monkeypatch.setattr(sys.modules[__name__], "_lagrangian_model",
                        lambda name: _rocking_jig_lagrangian())
    a, b = _first_order("jig_rocking", drive)
    system = networks.jig_rocking(ROCKED).system(drive)
    assert system.states[:8] == ("x_lra", "v_lra", "x_block", "v_block", "theta_block",
                                 "omega_block", "phi_block", "omega_phi_block")
    np.testing.assert_allclose(system.a, a, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(system.b, b, rtol=1e-12, atol=1e-12)


def test_a_height_off_the_blocks_face_is_refused():
    with pytest.raises(ValueError, match="lra_height must lie on the block's face"):
        networks.jig_rocking(LRAParameters(lra_height=0.03))
    with pytest.raises(ValueError, match="sensor_height must lie on the block's face"):
        networks.jig_rocking(LRAParameters(sensor_height=-0.0226))
