/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::couplingFields

Description
    The fluid state the force models read, with derived fields (gradients,
    vorticity) built on first request in a coupling step and dropped at the
    next: a scene whose models never ask for a field never builds it.

    In an MRF zone U is the absolute velocity of a flow held steady in the
    rotating frame, and the solver's change of U between steps is that
    frame's; the lab-frame material derivative the beads feel is then

        DU/Dt = dU/dt|rot + Omega x U + ((U - Omega x r).grad) U

    (the frame's time derivative of a rotating field adds Omega x U and
    takes -((Omega x r).grad) U). Outside the zones, and in a case without
    MRF, it is dU/dt + (U.grad) U as before, operation for operation.

\*---------------------------------------------------------------------------*/

#ifndef couplingFields_H
#define couplingFields_H

#include "volFields.H"
#include "uniformDimensionedFields.H"
#include "fvcGrad.H"
#include "fvcReconstruct.H"
#include "fvcCurl.H"
#include "fvcLaplacian.H"
#include "surfaceFields.H"
#include "MRFZoneList.H"

namespace Foam
{

class couplingFields
{
    const fvMesh& mesh_;
    const volVectorField& U_;
    const surfaceScalarField& phi_;
    const volScalarField& p_;
    const volScalarField& voidfraction_;
    //- The rotating zones (DU/Dt's frame terms)
    const MRFZoneList& MRF_;
    const vector g_;
    const scalar rhoF_;
    const scalar muF_;

    mutable autoPtr<volVectorField> gradP_;
    mutable autoPtr<volVectorField> Uflux_;
    mutable autoPtr<volVectorField> vorticity_;
    mutable autoPtr<volVectorField> laplacianU_;
    mutable autoPtr<volVectorField> DUDt_;
    //- Its local part dU/dt (implicit added mass gives the fluid this part)
    mutable autoPtr<volVectorField> ddtU_;
    //- U at the previous coupling step (kept only once DUDt is asked for)
    mutable autoPtr<volVectorField> Uprev_;
    mutable scalar tPrev_ = 0;

public:

    couplingFields
    (
        const volVectorField& U,
        const surfaceScalarField& phi,
        const volScalarField& p,
        const volScalarField& voidfraction,
        const MRFZoneList& MRF,
        const vector& g,
        const scalar rhoF,
        const scalar muF
    )
    :
        mesh_(U.mesh()),
        U_(U),
        phi_(phi),
        p_(p),
        voidfraction_(voidfraction),
        MRF_(MRF),
        g_(g),
        rhoF_(rhoF),
        muF_(muF)
    {}

    const fvMesh& mesh() const { return mesh_; }
    const volVectorField& U() const { return U_; }
    const volScalarField& p() const { return p_; }
    const volScalarField& voidfraction() const { return voidfraction_; }
    const vector& g() const { return g_; }
    scalar rhoF() const { return rhoF_; }
    scalar muF() const { return muF_; }

    //- Gradient of the kinematic dynamic pressure (p - g.x) [m/s2]
    const volVectorField& gradP() const
    {
        if (!gradP_.valid())
        {
            gradP_.reset(new volVectorField("gradPcoupling", fvc::grad(p_)));
        }
        return gradP_();
    }

    //- Interstitial velocity rebuilt from the superficial face fluxes
    const volVectorField& Uflux() const
    {
        if (!Uflux_.valid())
        {
            Uflux_.reset
            (
                new volVectorField("Uflux", fvc::reconstruct(phi_)/voidfraction_)
            );
        }
        return Uflux_();
    }

    //- Fluid vorticity curl(U) [1/s] (Saffman, Magnus, spin drag)
    const volVectorField& vorticity() const
    {
        if (!vorticity_.valid())
        {
            vorticity_.reset(new volVectorField("vorticityCoupling", fvc::curl(U_)));
        }
        return vorticity_();
    }

    //- laplacian(U) [1/(m s)] (Faxen term of the Basset force, Eq. 57)
    const volVectorField& laplacianU() const
    {
        if (!laplacianU_.valid())
        {
            laplacianU_.reset
            (
                new volVectorField("laplacianUCoupling", fvc::laplacian(U_))
            );
        }
        return laplacianU_();
    }

    //- Material derivative DU/Dt = dU/dt + (U.grad)U [m/s2], with the frame
    //  terms in MRF zones (see Description); dU/dt is the change of U since
    //  the last coupling step that asked (zero at the first), over the time
    //  between them (steps without particles skip it)
    const volVectorField& DUDt() const
    {
        if (!DUDt_.valid())
        {
            const scalar tNow = mesh_.time().value();
            const dimensionedScalar dt
            (
                "dt", dimTime, max(tNow - tPrev_, mesh_.time().deltaTValue())
            );
            ddtU_.reset
            (
                Uprev_.valid()
              ? new volVectorField("ddtUCoupling", (U_ - Uprev_())/dt)
              : new volVectorField
                (
                    IOobject("ddtUCoupling", mesh_.time().timeName(), mesh_),
                    mesh_,
                    dimensionedVector(dimAcceleration, Zero)
                )
            );
            if (MRF_.active())
            {
                volVectorField Urel("UrelCoupling", U_);
                MRF_.makeRelative(Urel);
                DUDt_.reset
                (
                    new volVectorField
                    (
                        "DUDtCoupling",
                        ddtU_() + (Urel & fvc::grad(U_)) + MRF_.DDt(U_)
                    )
                );
            }
            else
            {
                DUDt_.reset
                (
                    new volVectorField
                    (
                        "DUDtCoupling", ddtU_() + (U_ & fvc::grad(U_))
                    )
                );
            }
            Uprev_.reset(new volVectorField("Uprev", U_));
            tPrev_ = tNow;
        }
        return DUDt_();
    }

    //- The local part dU/dt of this step's DUDt [m/s2]
    const volVectorField& ddtU() const
    {
        DUDt();
        return ddtU_();
    }

    //- Forget the derived fields: the fluid has moved on
    void clearCache() const
    {
        gradP_.clear();
        Uflux_.clear();
        vorticity_.clear();
        laplacianU_.clear();
        DUDt_.clear();
        ddtU_.clear();
    }
};

} // namespace Foam

#endif
