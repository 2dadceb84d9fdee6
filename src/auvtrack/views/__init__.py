"""Pictures of a run: figures, panels, the video and the HTML report."""
