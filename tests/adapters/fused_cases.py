"""The transforms every compiled-step test runs, each with numbers of its own (the batched car's TTR)."""

CAR_CONFIG = "examples/car_rsl_rl.yaml"
TARGET = {"target": [4.0, 4.0, 0.75], "weights": [1, 1, 1], "angle_dims": [2]}
TRANSFORMS = {
    "progress": {"name": "progress", "params": {"scale": 100.0, "dt": 0.1}},
    "potential": {"name": "potential", "params": {"scale": 10.0}},
    "ttr": {"name": "ttr", "params": {"scale": 2.0, "cap": 8.0}},
    "sparse": {"name": "sparse"},
    "env": {"name": "env"},
    "distance": {"name": "distance", "params": {**TARGET, "scale": 3.0}},
    "distance_potential": {"name": "distance_potential", "params": {**TARGET, "scale": 5.0}},
    "distance_progress": {"name": "distance_progress", "params": {**TARGET, "scale": 50.0, "goal_reward": 900.0}},
}


def car_config(transform: str = "progress", **changes: object) -> dict:
    """The batched car's config with transform ``transform`` of :data:`TRANSFORMS` and sections ``changes``."""
    import yaml

    with open(CAR_CONFIG) as handle:
        config = yaml.safe_load(handle)
    config["transform"] = TRANSFORMS[transform]
    config.update(changes)
    return config
