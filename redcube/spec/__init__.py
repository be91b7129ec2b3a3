"""The spec language: YAML source with positions, pydantic models, the checked intermediate form."""
