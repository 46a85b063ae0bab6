"""OpenFOAM side: dictionaries and fields written from the templates in ``case_templates/``."""
