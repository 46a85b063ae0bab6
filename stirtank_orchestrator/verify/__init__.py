"""Verification scenes: small coupled runs judged against analytic physics."""
