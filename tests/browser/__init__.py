"""Helpers of the browser tests (headless Chromium through selenium)."""
