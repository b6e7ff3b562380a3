"""The compiled step of :class:`~ttr_adapters.rsl_rl.RslRlTTRReward` on the CPU.

On CPU tensors the wrapper's whole reward (the state that ended each env's step, the lookup,
the transform, the flags, the episode sums and the next step's previous values) runs as
one compiled call over the tensors' memory (:mod:`ttr_plugins.transforms.fused`), instead
of some forty torch operations of a few microseconds each. :func:`fused_stepper` says
whether a wrapper qualifies: a built-in transform, a plain TTR, flags from ``extras``,
termination or nowhere (not the TTR's sets), and ``state.nan: raise``. A step with a NaN
state falls back to the general path, which applies the NaN policy.

The general path is the reference: ``tests/adapters/test_rsl_rl.py`` checks both give the
same rewards, parts and logs on the same env.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch

from ttr_core.errors import ConfigError
from ttr_plugins.transforms.fused import FLAG_ARRAY, FLAG_NONE, FLAG_TERMINATED, fused_reward

# the kernel's reading of each EventDetector.kernel_mode (ttr_adapters.events)
_FLAG_MODES = {"array": FLAG_ARRAY, "terminated": FLAG_TERMINATED, "none": FLAG_NONE}


def fused_stepper(wrapper: Any) -> FusedStepper | None:
    """The compiled stepper of an :class:`~ttr_adapters.rsl_rl.RslRlTTRReward`, or None where it does not apply."""
    reward_fn = wrapper.reward_fn
    if wrapper.device is not None and torch.device(wrapper.device).type != "cpu":
        return None
    if reward_fn.nan_policy.mode != "raise":
        return None
    if any(detector.kernel_mode not in _FLAG_MODES for detector in wrapper.detectors.values()):
        return None
    if isinstance(wrapper._index, torch.Tensor):  # scattered columns: a copy per step, as on the general path
        return None
    fused = fused_reward(reward_fn.transform, reward_fn.ttr)
    return None if fused is None else FusedStepper(wrapper, fused)


class FusedStepper:
    """Runs the wrapper's reward for one step in compiled code; owns the previous-step buffers.

    Args:
        wrapper: the :class:`~ttr_adapters.rsl_rl.RslRlTTRReward`.
        fused: its transform's :class:`~ttr_plugins.transforms.fused.FusedVecReward`.
    """

    def __init__(self, wrapper: Any, fused: Any) -> None:
        self.wrapper, self.fused = wrapper, fused
        n = wrapper.num_envs
        self.sum_names = list(fused.sum_names)
        self._flags = [(_FLAG_MODES[wrapper.detectors[which].kernel_mode], getattr(wrapper.config, which).key)
                       for which in ("goal_detection", "collision_detection")]
        self._no_flags = np.zeros(n, dtype=np.bool_)
        self._gamma = float(wrapper.reward_fn.gamma)
        self._reset_known = wrapper.config.state.source == "obs"
        self._from_info = not self._reset_known
        # the kernel's output (reward, phi, then the sums of the episodes that ended), reused: what leaves a
        # step is copied out of it
        self._out = np.empty((2 + len(self.sum_names), n), dtype=np.float32)
        self._owned: dict[str, tuple[torch.Tensor, np.ndarray]] = {}
        self._sums: torch.Tensor | None = None
        self._sums_view: np.ndarray | None = None
        self._columns = wrapper._index  # a slice (scattered columns do not qualify), or None
        self._log_keys = [f"/ttr/ep_{name}" for name in self.sum_names]
        self._previous: tuple = ()  # the wrapper's three previous-step tensors, as last owned
        self._previous_views: tuple = ()

    def _own(self, name: str, dtype: torch.dtype) -> np.ndarray:
        """The wrapper's previous-step tensor ``name`` as a numpy view of a buffer this stepper owns
        (copied in when the general path has replaced it)."""
        value = getattr(self.wrapper, name)
        owned = self._owned.get(name)
        if owned is None or owned[0] is not value:
            value = value.detach().to(dtype=dtype, copy=True).contiguous()
            setattr(self.wrapper, name, value)
            owned = self._owned[name] = (value, value.numpy())
        return owned[1]

    def _previous_buffers(self) -> tuple:
        """``(prev_ttr, prev_valid, prev_states)`` as numpy views of buffers this stepper owns (:meth:`_own`),
        checked against the wrapper's attributes in one test per step."""
        wrapper, previous = self.wrapper, self._previous
        if (not previous or previous[0] is not wrapper._prev_ttr or previous[1] is not wrapper._prev_valid
                or previous[2] is not wrapper._prev_states):  # fmt: skip
            self._previous_views = (self._own("_prev_ttr", torch.float32), self._own("_prev_valid", torch.bool),
                                    self._own("_prev_states", torch.float32))
            self._previous = (wrapper._prev_ttr, wrapper._prev_valid, wrapper._prev_states)
        return self._previous_views

    def _flag(self, which: int, extras: dict) -> tuple[int, np.ndarray]:
        mode, key = self._flags[which]
        if mode != FLAG_ARRAY:
            return mode, self._no_flags
        value = extras.get(key)
        if value is None:
            name = ("goal_detection", "collision_detection")[which]
            raise ConfigError(f"{name}.key {key!r} is not in the env's extras (keys: {sorted(extras)})",
                              field=f"{name}.key", value=key)
        return mode, _host(value)

    def step(self, obs: Any, rewards: torch.Tensor, dones: torch.Tensor, extras: dict) -> torch.Tensor | None:
        """The shaped reward ``(N,)`` of the step (``extras`` gets ``ttr``, ``reward_original`` and the
        episode logs), or None where the general path must take this step (a NaN state)."""
        wrapper, n = self.wrapper, self.wrapper.num_envs
        done = _host(dones)
        time_outs = extras.get("time_outs")
        time_outs = self._no_flags if time_outs is None else _host(time_outs)
        states, final, use_final = self._states(obs, extras, done)
        goal_mode, goal = self._flag(0, extras)
        collision_mode, collided = self._flag(1, extras)
        out = self._out
        ended = self.fused.step(
            states, final, use_final, done, time_outs, goal_mode, goal, collision_mode, collided, _host(rewards),
            self._gamma, *self._previous_buffers(), self._reset_known, out, self._sums_buffer(),
        )  # fmt: skip
        if ended < 0:
            return None
        watch = wrapper.reward_fn.grid_watch
        if self.fused.beyond and not watch.warned:  # which states: a lookup of their own, once per wrapper
            phi, outside = np.empty(n), np.empty(n, dtype=np.bool_)
            self.fused.lookup(states, phi, outside)
            watch.check(states, outside)
        extras["ttr"], extras["reward_original"] = torch.from_numpy(out[1].copy()), rewards
        if ended:
            target = extras.setdefault("episode" if "episode" in extras else "log", {})
            target.update(zip(self._log_keys, torch.from_numpy(out[2:, :ended].copy()).unbind(0), strict=True))
        return torch.from_numpy(out[0].copy())

    def _sums_buffer(self) -> np.ndarray:
        """The wrapper's episode sums ``(T, N)`` as a numpy view (new zeros where the general path's sums
        have other rows)."""
        wrapper = self.wrapper
        sums = wrapper._sums
        if sums is None or sums is not self._sums:
            if sums is None or wrapper._sum_names != self.sum_names or sums.shape[1] != wrapper.num_envs:
                sums = wrapper._sums = torch.zeros((len(self.sum_names), wrapper.num_envs))
                wrapper._sum_names = self.sum_names
            self._sums, self._sums_view = sums, sums.numpy()
        return self._sums_view

    def _states(self, obs: Any, extras: dict, done: np.ndarray) -> tuple[np.ndarray, np.ndarray, bool]:
        """``(states, final_states, use_final)``: the rows :func:`~ttr_plugins.transforms.fused.vec_step` reads."""
        wrapper = self.wrapper
        if self._from_info:
            after = _host(wrapper._states_after(obs, extras, None))
            return after, after, False
        states = self._rows(obs)
        final = extras.get("final_obs")
        if final is not None:
            return states, self._rows(final), True
        if "terminal_state" in extras:
            return states, _host(extras["terminal_state"]), True
        if not done.any():
            return states, states, False
        if wrapper.missing_terminal == "previous":
            return states, self._own("_prev_states", torch.float32).copy(), True
        raise wrapper.missing_terminal_error()

    def _rows(self, obs: Any) -> np.ndarray:
        """The state columns ``(N, n)`` of an observation ``TensorDict``, as a numpy view (no torch indexing)."""
        rows = _host(obs[self.wrapper._group_key])
        return rows if self._columns is None else rows[:, self._columns]


def _host(tensor: torch.Tensor) -> np.ndarray:
    """A CPU tensor as a numpy view, of its own dtype (the kernel reads any); a flag column ``(N, 1)`` as ``(N,)``."""
    try:
        array = tensor.numpy()
    except RuntimeError:  # a tensor that requires grad
        array = tensor.detach().numpy()
    return array.reshape(-1) if array.ndim == 2 and array.shape[1] == 1 else array
