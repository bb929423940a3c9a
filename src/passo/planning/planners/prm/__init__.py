"""Roadmap planners: PRM and PRM*."""
