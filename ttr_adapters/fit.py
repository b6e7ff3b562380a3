"""``ttr fit``: a config's model parameters from the env itself.

Rolls out seeded random actions in the config's env, reads the state the way the wrapper
does (``state``, without the goal conditioning: the raw state in the model's coordinates),
and fits the model's parameters by least squares (:mod:`ttr_core.fit.model_fit`)::

    ttr fit examples/gallery/pendulum_ttr.yaml                  # print the fit and a model: snippet
    ttr fit CONFIG --steps 8000 --params max_speed,max_turn_rate --write fitted.yaml

The actions: each env holds an action for a random number of steps (geometric, mean
``hold``), so that a robot that lags its commands reaches them; half the actions are
corners of the action box, so that the limits are visited. The step that ends an episode is
left out (a collision, the goal or a reset can stop the robot in a way no model describes).
"""

from __future__ import annotations

import argparse
import math
import sys
from typing import Any

import numpy as np

from ttr_adapters.config import load_env_config
from ttr_adapters.extract import StateExtractor
from ttr_adapters.state_checks import check_observation_indices
from ttr_core.errors import ConfigError
from ttr_core.files import atomic_write_text
from ttr_core.fit.model_fit import ModelFit, Transitions, fit_model
from ttr_core.pipeline import build_model
from ttr_core.plugins.hookspecs import hookimpl


class _HeldActions:
    """Random actions ``(N, *shape)``, each held for a geometric number of steps of mean ``hold``."""

    def __init__(self, space: Any, num_envs: int, hold: float, rng: np.random.Generator) -> None:
        from gymnasium import spaces

        self.space, self.rng, self.p = space, rng, 1.0 / max(float(hold), 1.0)
        self.box = isinstance(space, spaces.Box)
        self.corners = self.box and bool(np.all(np.isfinite(space.low)) and np.all(np.isfinite(space.high)))
        space.seed(int(rng.integers(2**31)))
        self.current = np.stack([self._draw() for _ in range(num_envs)])

    def _draw(self) -> np.ndarray:
        if self.corners and self.rng.random() < 0.5:
            return np.where(self.rng.random(self.space.shape) < 0.5, self.space.low, self.space.high).astype(self.space.dtype)
        return np.asarray(self.space.sample())

    def __call__(self) -> np.ndarray:
        for i in np.flatnonzero(self.rng.random(len(self.current)) < self.p):
            self.current[i] = self._draw()
        return self.current.copy()


class _TensorSteps:
    """A tensor-stepped env (:class:`~ttr_adapters.rsl_rl_vecenv.TensorEnv`, as rsl-rl and skrl step it)
    seen as a ``SAME_STEP`` vector env of numpy arrays, for the rollout. With ``state.key`` set the
    observation is ``{key: obs}``, as :class:`~ttr_adapters.rsl_rl_vecenv.TensorEnvToRslRl` groups it."""

    metadata = {"autoreset_mode": "SAME_STEP"}

    def __init__(self, env: Any, key: str | None) -> None:
        import torch

        self.env, self.key, self.torch = env, key, torch
        self.num_envs, self.single_action_space = env.num_envs, env.single_action_space
        self.single_observation_space = getattr(env, "single_observation_space", None)
        self.unwrapped = env

    def _numpy(self, value: Any) -> Any:
        if isinstance(value, self.torch.Tensor):
            return value.detach().cpu().numpy()
        if isinstance(value, dict):
            return {k: self._numpy(v) for k, v in value.items()}
        return value

    def _obs(self, obs: Any) -> Any:
        obs = self._numpy(obs)
        return {self.key: obs} if self.key is not None and not isinstance(obs, dict) else obs

    def reset(self, seed: int | None = None) -> tuple[Any, dict]:
        return self._obs(self.env.reset_tensors(seed=seed)), {}

    def step(self, actions: np.ndarray) -> tuple:
        tensor = self.torch.as_tensor(actions, dtype=self.torch.float32, device=getattr(self.env, "device", "cpu"))
        obs, reward, terminated, truncated, info = self.env.step_tensors(tensor)
        return self._obs(obs), self._numpy(reward), self._numpy(terminated), self._numpy(truncated), self._numpy(info)


def _env_dt(env: Any) -> tuple[float, str] | None:
    """The env's ``dt`` attribute (gymnasium's classic and MuJoCo envs have one), else that of an
    env the unwrapped env holds (gymnasium-robotics' mazes keep their MuJoCo env in an attribute)."""
    base = getattr(env, "unwrapped", env)
    candidates = [(env, type(base).__name__), (base, type(base).__name__)]
    candidates += [(value, f"{type(base).__name__}.{name}") for name, value in vars(base).items()
                   if not name.startswith("_") and hasattr(type(value), "dt")]
    for target, where in candidates:
        value = getattr(target, "dt", None)
        if isinstance(value, (int, float)) and math.isfinite(value) and value > 0:
            return float(value), f"{where}.dt"
    return None


def collect_transitions(config: Any, steps: int = 4000, seed: int = 0, hold: float = 5.0, dt: float | None = None,
                        env: Any = None) -> tuple[Transitions, dict]:
    """Roll out held random actions and return the transitions and what was used.

    Args:
        config: an env-wrapping config (path, dict or model) with an ``env`` section, or any
            config when ``env`` is given.
        steps: transitions to collect (over all sub-envs of a vector env).
        seed: seeds the env's resets and the actions.
        hold: mean number of steps an action is held.
        dt: the time one step takes in the model's time unit; None takes the transform's
            ``dt``, else the env's ``dt`` attribute.
        env: an env to use instead of building the config's: a gymnasium env, a vector env,
            or a tensor-stepped env (``reset_tensors`` / ``step_tensors``, as for rsl-rl).

    Returns:
        The :class:`~ttr_core.fit.model_fit.Transitions` (with the actions when the action space
        is a box of the model's control shape) and ``{"dt": ..., "dt_from": ..., "env": ...}``.
    """
    import gymnasium as gym
    from gymnasium import spaces
    from gymnasium.vector import VectorEnv

    from ttr_adapters.gymnasium import make_env_from_spec

    cfg = load_env_config(config)
    if steps < 10:
        raise ConfigError(f"ttr fit: steps={steps} is too few; collect a few thousand", field="steps", value=steps)
    if env is None:
        if cfg.env is None:
            raise ConfigError("ttr fit: the config has no 'env' section; add env: {id: ...}", field="env", value=None)
        env = make_env_from_spec(cfg.env)
    if not isinstance(env, (gym.Env, VectorEnv)) and callable(getattr(env, "step_tensors", None)):
        env = _TensorSteps(env, cfg.state.key)
    model = build_model(cfg.model.name, cfg.model.params)
    vector = not isinstance(env, gym.Env)
    space = env.single_action_space if vector else env.action_space
    observation_space = env.single_observation_space if vector else env.observation_space
    if observation_space is not None and not isinstance(env, _TensorSteps):
        check_observation_indices(cfg.state, observation_space)
    extract = StateExtractor(cfg.state, model.state_dim)
    dt_from = "--dt"
    if dt is None:
        dt, dt_from = (cfg.transform.params or {}).get("dt") if cfg.transform else None, "transform.params.dt"
    if dt is None and _env_dt(env) is not None:
        dt, dt_from = _env_dt(env)
    if dt is None:
        raise ConfigError("ttr fit: this env has no dt attribute and the transform no dt, so the time one step "
                          "takes is unknown; give --dt (seconds per step in the model's time unit; 1 for a model "
                          "whose time is counted in steps)", field="dt", value=None)
    num_envs = env.num_envs if vector else 1
    actions = _HeldActions(space, num_envs, hold, np.random.default_rng(seed))
    keep_actions = isinstance(space, spaces.Box) and space.shape == (model.control_dim,)
    rows: dict[str, list] = {"s": [], "s2": [], "a": []}
    next_step_reset = vector and "NEXT_STEP" in str(getattr(env, "metadata", {}).get("autoreset_mode", "NEXT_STEP"))
    obs, info = env.reset(seed=seed)
    state = extract(env, obs, info, batched=vector).reshape(num_envs, -1)
    collected, resetting = 0, np.zeros(num_envs, dtype=bool)
    from tqdm.auto import tqdm

    with tqdm(total=steps, desc="ttr fit: rollout", unit="step", file=sys.stderr, leave=False, mininterval=0.5) as bar:
        while collected < steps:
            action = actions()
            obs, _, terminated, truncated, info = env.step(action if vector else action[0])
            ended = np.atleast_1d(np.logical_or(terminated, truncated))
            following = extract(env, obs, info, batched=vector).reshape(num_envs, -1)
            kept = ~ended & ~resetting  # a NEXT_STEP vector env resets on the step after an end
            resetting = ended if next_step_reset else resetting
            rows["s"].append(state[kept]), rows["s2"].append(following[kept]), rows["a"].append(action[kept])
            collected += int(kept.sum())
            bar.update(int(kept.sum()))
            if not vector and ended[0]:
                obs, info = env.reset()
                following = extract(env, obs, info).reshape(1, -1)
            state = following
    grid = cfg.grid
    periods = {int(d): float(grid.upper[d]) - float(grid.lower[d]) for d in grid.periodic}
    data = Transitions(np.concatenate(rows["s"])[:steps], np.concatenate(rows["s2"])[:steps], float(dt),
                       np.concatenate(rows["a"])[:steps].astype(float) if keep_actions else None, periods)
    return data, {"dt": float(dt), "dt_from": dt_from, "env": cfg.env.id if cfg.env else type(env).__name__}


def _rounded(value: Any) -> Any:
    """Numbers to 4 significant digits, for a config a person reads."""
    if isinstance(value, dict):
        return {k: _rounded(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_rounded(v) for v in value]
    if isinstance(value, float):
        return float(f"{value:.4g}")
    return value


def model_snippet(fit: ModelFit, config: Any) -> dict:
    """The config's ``model`` section with the fitted parameters (decomposition kept)."""
    section = load_env_config(config).model.model_dump(exclude_none=True)
    section["params"] = _rounded(fit.params)
    return {"model": section}


def report(fit: ModelFit, used: dict) -> str:
    """The fit as text: what was used, each parameter, the residuals per state."""
    lines = [
        f"ttr fit: {fit.samples} transitions of {used['env']}, dt = {used['dt']:g} ({used['dt_from']}); model "
        f"{fit.model!r}, controls from {'the env actions' if fit.controls == 'action' else 'each step (inferred)'}, "
        f"f evaluated at the step's {fit.at}",
        "",
        "| parameter | kind | config | fitted | std. error |",
        "| --- | --- | --- | --- | --- |",
    ]
    for p in fit.parameters:
        error = "-" if p.stderr is None else f"{p.stderr:.2g}"
        lines.append(f"| {p.name} | {p.kind} | {p.initial:.4g} | {p.value:.4g} | {error} |")
    lines += ["", "| state | RMS of ds/dt - f, all steps | on the explained steps | variance explained |",
              "| --- | --- | --- | --- |"]
    for name, rms, inlier_rms, share in zip(fit.state_names, fit.residual_rms, fit.inlier_rms, fit.explained,
                                            strict=True):
        lines.append(f"| {name} | {rms:.3g} | {inlier_rms:.3g} | {'-' if not np.isfinite(share) else f'{share:.1%}'} |")
    lines.append(f"\nThe fitted model explains {fit.explained_share:.1%} of the steps (each residual within 3 robust "
                 "sigmas, or 10 % of the derivative's spread); the control bounds come from these.")
    if fit.outside is not None:
        lines.append(f"{fit.outside:.1%} of them need controls outside the fitted control set.")
    lines += [f"left as configured: {s}" for s in fit.skipped]
    return "\n".join(lines)


def _cmd_fit(args: argparse.Namespace) -> int:
    import yaml

    names = [n.strip() for n in args.params.split(",") if n.strip()] if args.params else None
    cfg = load_env_config(args.config)
    data, used = collect_transitions(args.config, steps=args.steps, seed=args.seed, hold=args.hold, dt=args.dt)
    fit = fit_model(cfg.model.name, cfg.model.params, data, names, controls=args.controls, at=args.at,
                    quantile=args.quantile)
    print(report(fit, used))
    snippet = yaml.safe_dump(model_snippet(fit, args.config), sort_keys=False, default_flow_style=None)
    print("\n# the fitted model section, for the config:\n" + snippet)
    if args.write:
        full = cfg.model_dump(exclude_none=True, exclude_unset=True)
        full.update(model_snippet(fit, args.config))
        atomic_write_text(args.write, yaml.safe_dump(full, sort_keys=False, default_flow_style=None))
        print(f"wrote {args.write}")
    return 0


@hookimpl
def ttr_add_cli_commands(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "fit", help="fit the config's model parameters to random rollouts of its env",
        description="Roll out seeded random actions in the config's env and fit its model's parameters "
                    "(speeds, turn rates, thrust bounds, CasADi constants) by least squares; print the fit, "
                    "its residuals and the model section for the config (docs/fit.md).",
    )  # fmt: skip
    parser.add_argument("config", help="an env-wrapping config YAML with an env section")
    parser.add_argument("--steps", type=int, default=4000, help="transitions to collect (default 4000)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the resets and actions (default 0)")
    parser.add_argument("--dt", type=float, default=None,
                        help="time per env step in the model's unit (default: transform dt, else the env's dt)")
    parser.add_argument("--params", default=None, help="comma-separated parameters to fit (default: every one)")
    parser.add_argument("--controls", choices=("auto", "action", "inferred"), default="auto",
                        help="controls of the dynamics fit: the env's actions (auto: when they have the "
                             "model's control shape) or inferred from each step")
    parser.add_argument("--at", choices=("auto", "start", "midpoint"), default="auto",
                        help="where f is evaluated (auto: whichever fits better)")
    parser.add_argument("--quantile", type=float, default=0.01,
                        help="control bounds fit the inferred controls' quantile and 1 - quantile (default 0.01)")
    parser.add_argument("--hold", type=float, default=5.0, help="mean steps an action is held (default 5)")
    parser.add_argument("--write", default=None, metavar="PATH", help="also write the config with the fitted model")
    parser.set_defaults(func=_cmd_fit)
