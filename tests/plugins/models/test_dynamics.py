"""Property tests of the built-in models: shapes, values, optimal control."""

import numpy as np
import pytest

from ttr_plugins.models.car5d import Car5D
from ttr_plugins.models.casadi_model import CasadiDynamics
from ttr_plugins.models.dubins import DubinsCar
from ttr_plugins.models.quadrotor import PlanarQuadrotor
from ttr_plugins.models.simple import DoubleIntegrator, Isotropic

SEED = 42
CASADI_PENDULUM = CasadiDynamics.from_expressions(
    states=["q", "dq"], controls=["u"], f=["dq", "-9.81*sin(q) + u*cos(q)"], control_lower=[-2], control_upper=[2]
)
CASADI_NONAFFINE = CasadiDynamics.from_expressions(
    states=["x", "y"], controls=["u"], f=["cos(u)", "sin(u) + 0.1*x"], control_lower=[-1.5], control_upper=[1.5],
    control_points_per_dim=41,
)
MODELS = [
    DubinsCar(speed=1.5, max_turn_rate=0.7),
    DoubleIntegrator(max_accel=2.0),
    Isotropic(dim=3, max_speed=1.3),
    Car5D(max_linear_accel=0.5, max_angular_accel=2.0),
    PlanarQuadrotor(),
    PlanarQuadrotor(min_thrust=2.0, max_thrust=10.0, arm_length=0.3),
    CASADI_PENDULUM,
    CASADI_NONAFFINE,
]


def _ids(model):
    return type(model).__name__


@pytest.mark.parametrize("model", MODELS, ids=_ids)
def test_vectorized_shapes(model):
    """f, optimal_control and partial_max_magnitudes are batched over (N, n)."""
    rng = np.random.default_rng(SEED)
    s = rng.normal(size=(7, model.state_dim))
    u = model.optimal_control(s, rng.normal(size=s.shape))
    assert u.shape == (7, model.control_dim)
    assert model.f(s, u).shape == s.shape
    assert model.partial_max_magnitudes(s).shape == s.shape


@pytest.mark.parametrize("model", MODELS, ids=_ids)
def test_optimal_control_minimizes_p_dot_f(model):
    """No control in a dense sample gives a smaller p.f than the optimal control."""
    rng = np.random.default_rng(SEED)
    s, p = rng.normal(size=(50, model.state_dim)), rng.normal(size=(50, model.state_dim))
    best = np.einsum("ni,ni->n", p, model.f(s, model.optimal_control(s, p)))
    samples = model.control_samples(9 if model.control_dim < 3 else 5)
    if isinstance(model, type(CASADI_NONAFFINE)):  # exact only up to its own control sample
        samples = model.control_samples(model.control_points_per_dim)
    if getattr(model, "control_set", "box") == "ball":
        r = model.max_speed
        samples = samples[np.linalg.norm(samples, axis=1) <= r]
    for a in samples:
        val = np.einsum("ni,ni->n", p, model.f(s, np.tile(a, (50, 1))))
        assert (best <= val + 1e-9).all()


@pytest.mark.parametrize("model", MODELS, ids=_ids)
def test_magnitudes_bound_every_control(model):
    """partial_max_magnitudes bounds |f_i| for every sampled control."""
    rng = np.random.default_rng(SEED)
    s = rng.normal(size=(30, model.state_dim))
    bound = model.partial_max_magnitudes(s)
    for a in model.control_samples(5):
        a = a if np.linalg.norm(a) <= getattr(model, "max_speed", np.inf) else a / np.linalg.norm(a) * model.max_speed
        assert (np.abs(model.f(s, np.tile(a, (30, 1)))) <= bound + 1e-9).all()


@pytest.mark.parametrize("model", MODELS, ids=_ids)
def test_f_ignores_the_states_outside_its_declared_dependence(model):
    """Moving the states that state_dependence leaves out changes f for no control (declared exactly)."""
    dependence = model.state_dependence()
    assert dependence is not None and all(0 <= d < model.state_dim for d in dependence)
    rng = np.random.default_rng(SEED)
    s = rng.normal(size=(40, model.state_dim))
    moved = s.copy()
    others = [d for d in range(model.state_dim) if d not in dependence]
    moved[:, others] += 5 * rng.normal(size=(40, len(others)))
    for a in model.control_samples(3):
        u = np.tile(a, (40, 1))
        np.testing.assert_array_equal(model.f(moved, u), model.f(s, u))


def test_declared_dependences_of_the_built_in_models():
    """Each model lists the states its dynamics read: Dubins theta, the quadrotor its velocities and attitude."""
    assert DubinsCar().state_dependence() == (2,)
    assert Car5D().state_dependence() == (2, 3, 4)
    assert PlanarQuadrotor().state_dependence() == (1, 3, 4, 5)
    assert DoubleIntegrator().state_dependence() == (1,)
    assert Isotropic(dim=2).state_dependence() == ()
    assert CASADI_PENDULUM.state_dependence() == (0, 1)
    assert CASADI_NONAFFINE.state_dependence() == (0,)  # from the symbolic graph: only x appears


def test_dubins_hand_values():
    """Dubins f matches (v cos theta, v sin theta, omega)."""
    car = DubinsCar(speed=2.0)
    f = car.f(np.array([[0.0, 0.0, np.pi / 2]]), np.array([[0.5]]))
    np.testing.assert_allclose(f, [[0.0, 2.0, 0.5]], atol=1e-12)


def test_models_hash_by_value():
    """Equal parameters give equal, equally hashed models."""
    assert DubinsCar(1.0, 1.0) == DubinsCar(1.0, 1.0)
    assert hash(DubinsCar(1.0, 1.0)) == hash(DubinsCar(1.0, 1.0))
    assert DubinsCar(1.0, 1.0) != DubinsCar(2.0, 1.0)


def test_car5d_hand_values():
    """Car5D f matches Eq. (5d_car) at a hand-computed state."""
    car = Car5D(max_linear_accel=1.0, max_angular_accel=1.0)
    f = car.f(np.array([[1.0, 2.0, np.pi / 3, 2.0, -0.5]]), np.array([[0.25, -1.0]]))
    np.testing.assert_allclose(f, [[2.0 * 0.5, 2.0 * np.sqrt(3) / 2, -0.5, 0.25, -1.0]], atol=1e-12)


def test_quadrotor_hand_values():
    """PlanarQuadrotor f matches Eq. (6d_quad), signs included, at a hand-computed state."""
    q = PlanarQuadrotor()
    s = np.array([[0.3, 1.0, 2.0, -0.5, np.pi / 6, 0.4]])
    t1, t2 = 6.0, 4.0
    m, cd, cpsi, iyy, arm = 1.25, 0.25, 0.02255, 0.03, 0.5
    expected = [
        1.0,
        -cd * 1.0 / m + (t1 + t2) * 0.5 / m,
        -0.5,
        -(m * 9.81 + cd * -0.5) / m + (t1 + t2) * np.cos(np.pi / 6) / m,
        0.4,
        -cpsi * 0.4 / iyy + arm * (t1 - t2) / iyy,
    ]
    np.testing.assert_allclose(q.f(s, np.array([[t1, t2]])), [expected], rtol=1e-12)
    assert q.control_bounds[1].tolist() == [18.39, 18.39]
    assert abs(18.39 - 1.5 * m * 9.81) < 0.01


def test_quadrotor_default_split_is_closed():
    """The default subsystems (x, v_x, psi, omega), (z, v_z, psi, omega) pass the closedness check."""
    from ttr_core.problem.decomposed_model import Decomposed

    split = Decomposed(PlanarQuadrotor(), PlanarQuadrotor.default_subsystems)
    for k in range(2):
        assert split.subsystem_model(k).state_dim == 4


def test_casadi_affinity_detection():
    """Affine expressions give the bang-bang model; u inside a nonlinearity gives the sampled one."""
    from ttr_core.problem.dynamics import ControlAffineDynamics, SampledControlDynamics

    assert isinstance(CASADI_PENDULUM, ControlAffineDynamics)
    assert isinstance(CASADI_NONAFFINE, SampledControlDynamics)
    assert not isinstance(CASADI_NONAFFINE, ControlAffineDynamics)


def test_casadi_matches_builtin_dubins_pointwise():
    """A CasADi Dubins car has the same f, drift and G as the built-in one."""
    import casadi as ca

    s, u = ca.SX.sym("s", 3), ca.SX.sym("u", 1)
    model = CasadiDynamics.from_symbols(s, u, ca.vertcat(1.5 * ca.cos(s[2]), 1.5 * ca.sin(s[2]), u), ([-0.7], [0.7]))
    ref = DubinsCar(speed=1.5, max_turn_rate=0.7)
    rng = np.random.default_rng(SEED)
    states, controls = rng.normal(size=(40, 3)), rng.uniform(-0.7, 0.7, size=(40, 1))
    np.testing.assert_allclose(model.f(states, controls), ref.f(states, controls), atol=1e-14)
    np.testing.assert_allclose(model.control_jacobian(states), ref.control_jacobian(states), atol=1e-14)
    np.testing.assert_allclose(model.drift(states), ref.drift(states), atol=1e-14)


@pytest.mark.parametrize(
    "expression, token",
    [
        ("__import__('os').system('true')", "__import__"),
        ("x + foo", "foo"),
        ("x.real", "x.real"),
        ("[x, u]", "[x, u]"),
        ("x if u else 1", "x if u else 1"),
        ("open('f')", "open"),
    ],
)
def test_casadi_rejects_unsafe_expressions(expression, token):
    """Names, calls and constructs outside the whitelist raise ConfigError naming the token and field."""
    from ttr_core.errors import ConfigError

    with pytest.raises(ConfigError) as info:
        CasadiDynamics.from_expressions(states=["x"], controls=["u"], f=[expression], control_lower=[-1], control_upper=[1])
    assert token in str(info.value) and "model.params.f[0]" in str(info.value)


def test_casadi_rejects_mismatched_declarations():
    """Wrong expression count, duplicate names and bad bounds name the field."""
    from ttr_core.errors import ConfigError

    with pytest.raises(ConfigError, match=r"model.params.f: give one expression per state"):
        CasadiDynamics.from_expressions(states=["x", "v"], controls=["u"], f=["v"], control_lower=[-1], control_upper=[1])
    with pytest.raises(ConfigError, match="distinct names"):
        CasadiDynamics.from_expressions(states=["x"], controls=["x"], f=["x"], control_lower=[-1], control_upper=[1])
    with pytest.raises(ConfigError, match=r"control_bounds\[0\]"):
        CasadiDynamics.from_expressions(states=["x"], controls=["u"], f=["u"], control_lower=[-1, 0], control_upper=[1])


def test_casadi_config_form_through_registry():
    """The registered 'casadi' model builds from config params, and a bad one names model.params."""
    from ttr_core.errors import ConfigError
    from ttr_core.pipeline import build_model

    model = build_model(
        "casadi",
        {"states": ["x", "v"], "controls": ["a"], "f": ["v", "k*a"], "constants": {"k": 2.0},
         "control_lower": [-1], "control_upper": [1]},
    )
    np.testing.assert_allclose(model.f(np.array([[0.0, 3.0]]), np.array([[0.5]])), [[3.0, 1.0]])
    with pytest.raises(ConfigError, match="model.params"):
        build_model("casadi", {"states": ["x"], "controls": ["a"], "f": ["a"], "control_lower": [-1], "bogus": 1})
