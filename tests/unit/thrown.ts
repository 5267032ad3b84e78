// What a synchronous call threw, for tests that inspect the error itself (its code, message, cause).

/** The error `action` throws (the test fails when it throws none). */
export function thrown(action: () => unknown): unknown {
  try {
    action();
  } catch (error) {
    return error;
  }
  throw new Error('expected a throw');
}
