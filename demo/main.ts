// The demo site imports only the public entry, like any user.
import { VERSION } from '../src/index.ts';

const app = document.querySelector<HTMLElement>('#app');
if (app) app.textContent = `speechface ${VERSION}`;
