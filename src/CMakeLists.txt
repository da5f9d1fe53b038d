# CLI sources: added by the sbmpo-plan work
