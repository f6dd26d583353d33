"""What the add-on does with a sculpture: build it, rebuild it live, check it as a print,
colour its result, connect its features, jitter it. Operators and the headless entries
call these; they read and write the model."""
