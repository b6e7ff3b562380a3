"""Built-in reward transforms, registered through the ``ttr_register_transforms`` hook."""

from __future__ import annotations

from ttr_core.plugins.hookspecs import hookimpl


@hookimpl
def ttr_register_transforms() -> dict[str, type]:
    from ttr_plugins.transforms.rewards import (
        DistanceReward,
        EnvReward,
        SparseReward,
        TTRShapedReward,
    )
    from ttr_plugins.transforms.shaping import (
        DistancePotentialShaping,
        DistanceProgressReward,
        PotentialShaping,
        TTRProgressReward,
    )

    return {"ttr": TTRShapedReward, "distance": DistanceReward, "sparse": SparseReward, "potential": PotentialShaping,
            "distance_potential": DistancePotentialShaping, "progress": TTRProgressReward,
            "distance_progress": DistanceProgressReward, "env": EnvReward}
