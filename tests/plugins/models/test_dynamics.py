"""Property tests of the built-in models: shapes, values, optimal control."""

import numpy as np
import pytest

from ttr_plugins.models.dubins import DubinsCar
from ttr_plugins.models.simple import DoubleIntegrator, Isotropic

SEED = 42
MODELS = [DubinsCar(speed=1.5, max_turn_rate=0.7), DoubleIntegrator(max_accel=2.0), Isotropic(dim=3, max_speed=1.3)]


@pytest.mark.parametrize("model", MODELS, ids=lambda m: type(m).__name__)
def test_vectorized_shapes(model):
    """f, optimal_control and partial_max_magnitudes are batched over (N, n)."""
    rng = np.random.default_rng(SEED)
    s = rng.normal(size=(7, model.state_dim))
    u = model.optimal_control(s, rng.normal(size=s.shape))
    assert u.shape == (7, model.control_dim)
    assert model.f(s, u).shape == s.shape
    assert model.partial_max_magnitudes(s).shape == s.shape


@pytest.mark.parametrize("model", MODELS, ids=lambda m: type(m).__name__)
def test_optimal_control_minimizes_p_dot_f(model):
    """No control in a dense sample gives a smaller p.f than the optimal control."""
    rng = np.random.default_rng(SEED)
    s, p = rng.normal(size=(50, model.state_dim)), rng.normal(size=(50, model.state_dim))
    best = np.einsum("ni,ni->n", p, model.f(s, model.optimal_control(s, p)))
    samples = model.control_samples(9)
    if getattr(model, "control_set", "box") == "ball":
        r = model.max_speed
        samples = samples[np.linalg.norm(samples, axis=1) <= r]
    for a in samples:
        val = np.einsum("ni,ni->n", p, model.f(s, np.tile(a, (50, 1))))
        assert (best <= val + 1e-9).all()


@pytest.mark.parametrize("model", MODELS, ids=lambda m: type(m).__name__)
def test_magnitudes_bound_every_control(model):
    """partial_max_magnitudes bounds |f_i| for every sampled control."""
    rng = np.random.default_rng(SEED)
    s = rng.normal(size=(30, model.state_dim))
    bound = model.partial_max_magnitudes(s)
    for a in model.control_samples(5):
        a = a if np.linalg.norm(a) <= getattr(model, "max_speed", np.inf) else a / np.linalg.norm(a) * model.max_speed
        assert (np.abs(model.f(s, np.tile(a, (30, 1)))) <= bound + 1e-9).all()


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
