"""phase_space"""
