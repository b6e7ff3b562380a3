# The documentation site: `make docs` builds it offline into out/site, in strict mode
# (warnings are errors); .ci/run checks it through `make test`.
site_name: ttr-shaping
site_description: Time-to-reach rewards for reinforcement learning, from a robot's approximate dynamics.
docs_dir: docs
site_dir: out/site
theme:
  name: material
  features: [navigation.sections, navigation.top, content.code.copy, search.highlight]
  palette: {primary: indigo}
  font: false   # system fonts: the site loads nothing from outside (no Google Fonts offline)
hooks:
  - docs/_hooks/repo_links.py
  - docs/_hooks/api_pages.py
  - docs/_hooks/math.py
exclude_docs: |
  _hooks/
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: google
            show_source: false
            show_root_heading: true
            members_order: source
            show_signature_annotations: false
            separate_signature: true
            filters: ["!^_"]
            docstring_options:
              warn_unknown_params: false
markdown_extensions:
  - admonition
  - tables
  - attr_list
  - toc: {permalink: true}
  - pymdownx.superfences
  - pymdownx.highlight
  - pymdownx.arithmatex: {generic: true}   # TeX to MathML at build time: docs/_hooks/math.py
  - pymdownx.snippets: {base_path: ["."], check_paths: true}
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Concepts: concepts.md
  - Tutorials:
      - tutorials/index.md
      - 1. Register a dynamics plugin: tutorial-plugin-package.md
      - 2. Wrap any gym env by config: tutorials/wrap-by-config.md
      - 3. Use it from an RL project: tutorials/rl-projects.md
      - 4. CasADi-declared dynamics: tutorials/casadi.md
      - 5. Decomposition: tutorials/decomposition.md
      - 6. Choosing a solver and a grid: tutorials/solvers-and-grids.md
  - User guide:
      - Grid: grid.md
      - Models: models.md
      - Goal and obstacle sets: sets.md
      - Solvers: solvers.md
      - The TTR artifact: ttr-artifact.md
      - Config reference: config.md
      - Command line: cli.md
      - Fitting a model to an env: fit.md
      - Reward transforms: transforms.md
      - Registry and hooks: registry.md
      - Writing a plugin: writing-a-plugin.md
      - Reliability: reliability.md
      - Architecture: architecture.md
  - Built-in models:
      - Dubins car: models/dubins.md
      - Differential drive: models/diff-drive.md
      - 5-D car: models/car5d.md
      - Planar quadrotor: models/planar-quadrotor.md
      - CasADi: models/casadi.md
  - Tasks:
      - TTRCar-v0 and the batched car: tasks/car.md
      - TTRPlanarQuad-v0: tasks/planar-quadrotor.md
      - pybullet helpers: pybullet.md
  - Adapters:
      - gymnasium: gymnasium.md
      - Stable-Baselines3: sb3.md
      - rl-zoo3: rl-zoo3.md
      - rsl-rl: rsl-rl.md
      - skrl: skrl.md
      - TorchRL: torchrl.md
      - PettingZoo: pettingzoo.md
  - Results:
      - Experiments: experiments.md
      - Does the TTR reward help?: results.md
      - Gallery of wrapped envs: gallery.md
  - API reference:
      - Overview: api.md
      - ttr_core: reference/ttr_core.md
      - ttr_plugins: reference/ttr_plugins.md
      - ttr_tasks: reference/ttr_tasks.md
      - ttr_adapters: reference/ttr_adapters.md
      - ttr_experiments: reference/ttr_experiments.md
  - Changelog: changelog.md
