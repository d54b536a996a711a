"""Processor in the loop: the open-loop replay (pil) and the closed loop beside the SIL (pil_loop)."""
