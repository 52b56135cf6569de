"""Packages for setuptools (the metadata is in pyproject.toml).

Only one thing needs code: the top-level ``configs/`` folder (the layout the docs
promise) ships inside the package as ``creep_env/configs``, data only, so that
``creep train --config NAME`` and ``creep demo`` find the maintained configs outside a
checkout (``creep_env.config_files``) without a generic top-level ``configs`` package.
"""

from setuptools import find_packages, setup

CONFIG_PACKAGES = ["creep_env.configs", "creep_env.configs.benchmark", "creep_env.configs.zoo"]

setup(
    packages=[*find_packages(include=["creep_env*", "agents*"]), *CONFIG_PACKAGES],
    package_dir={"creep_env.configs": "configs"},
    package_data={
        "creep_env": ["py.typed", "scores.json"],
        "creep_env.configs": ["*.yaml", "README.md"],
        "creep_env.configs.benchmark": ["*.yaml"],
        "creep_env.configs.zoo": ["*.yml"],
    },
)
