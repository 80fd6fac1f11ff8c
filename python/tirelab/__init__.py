"""tirelab"""
