// The page's option controls take their defaults, ranges and help from the core's option schemas
// (Formwerk.optionsSchema, sent by the worker at start): an input marked data-option="schema.key"
// shows the core's default, a number input the core's range. A slider keeps the span the page
// chose for it, within the core's range. The page never checks the values itself: the core
// refuses a bad one with a message that names the option.
export function applyOptionSchema(schema) {
  for (const input of document.querySelectorAll('[data-option]')) {
    const [name, key] = input.dataset.option.split('.');
    const spec = schema[name]?.options.find((o) => o.key === key);
    if (!spec) throw new Error(`the page's control ${input.id} names an unknown option ${input.dataset.option}`);
    const scale = input.dataset.optionScale === 'pi' ? Math.PI : 1;  // an angle shown in units of pi
    const shown = (v) => String(+(v / scale).toPrecision(12));
    if (spec.type === 'numbers') input.value = spec.default.map(shown).join(',');
    else if (spec.type === 'choice') input.value = spec.default;
    else if (spec.default !== undefined) input.value = shown(spec.default);
    if (input.type === 'number') {
      if (spec.min !== undefined) input.min = shown(spec.min);
      if (spec.max !== undefined) input.max = shown(spec.max);
    } else if (input.type === 'range') {
      if (spec.min !== undefined && Number(input.min) < spec.min / scale) input.min = shown(spec.min);
      if (spec.max !== undefined && Number(input.max) > spec.max / scale) input.max = shown(spec.max);
    }
    input.title ||= `${spec.help} (${spec.constraint})`;
  }
}
