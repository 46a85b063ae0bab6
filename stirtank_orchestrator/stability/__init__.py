"""The stability matrix: stiff and extreme scenes, each stable or refused at pre-flight."""
