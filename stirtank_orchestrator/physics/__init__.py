"""Analytic physics the verification scenes are judged against."""
