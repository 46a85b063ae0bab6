"""LIGGGHTS side: input scripts written from the templates in ``liggghts_inputs/``."""
