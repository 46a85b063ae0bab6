// Volume-averaged momentum (thesis Eq. 10 / 13) with the particle momentum
// exchange split into an implicit part (Ksl, on the diagonal) and explicit
// sources. With eps = 1 and no coupling every term below is pimpleFoam's.

MRF.correctBoundaryVelocity(U);

tmp<fvVectorMatrix> tUEqn
(
    fvm::ddt(voidfraction, U) + fvm::div(phi, U)
  + MRF.DDt(voidfraction, U)
  + turbulence->divDevRhoReff(voidfraction, U)
 ==
    fvOptions(U)
);
fvVectorMatrix& UEqn = tUEqn.ref();

if (coupling.valid())
{
    UEqn += fvm::Sp(coupling->Ksl(), U) - coupling->KslUs() - coupling->fReaction();
    if (tFrameRate.valid())
    {
        // d(eps U)/dt + div(phi U) = eps DU/Dt + U (d(eps)/dt + div(phi)), and
        // in the MRF zones continuity leaves -U (Omega x r).grad(eps) there
        UEqn += fvm::SuSp(tFrameRate(), U);
    }
    if (form == vansForm::B)
    {
        // -grad(p_total) + eps g = -grad(p) - (1 - eps) g (p without the head)
        UEqn += (1 - voidfraction)*dimensionedVector("g", dimAcceleration, gravity);
    }
}

UEqn.relax();

fvOptions.constrain(UEqn);

if (pimple.momentumPredictor())
{
    solve(UEqn == -pressureWeight*fvc::grad(p));

    fvOptions.correct(U);
    monitor.checkFinite(U, runTime.value());
}
