"""Shared fixtures: the declared models and their CasADi functions."""

import pytest

from lolnmpc_codegen.functions import model_functions
from lolnmpc_codegen.models import ALL_MODELS, lol_model, standard_model


@pytest.fixture(scope="session")
def models():
    """Every declared model, by name."""
    return {model.name: model for model in (declare() for declare in ALL_MODELS)}


@pytest.fixture(scope="session")
def functions(models):
    """Every model's CasADi functions, by model name."""
    return {name: model_functions(model) for name, model in models.items()}


@pytest.fixture(scope="session")
def lol():
    return lol_model()


@pytest.fixture(scope="session")
def standard():
    return standard_model()
